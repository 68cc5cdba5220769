"""The rules of tests/prose.py on small pages: what counts as a quoted number, what binds it, and that moving a
computed value makes a page fail."""
from prose import quoted_numbers, unbound


def page(markdown, code, output):
    return {"cells": [{"cell_type": "markdown", "source": markdown},
                      {"cell_type": "code", "source": code,
                       "outputs": [{"output_type": "stream", "name": "stdout", "text": output}]}]}


def test_a_quoted_number_is_bound_by_a_printed_one_at_its_own_digits():
    assert unbound(page("LPC₁ lies at 143.05 km/h.", "print(v)", "LPC1 at 143.048123 km/h"), []) == []
    assert unbound(page("LPC₁ lies at 143.048 km/h.", "print(v)", "LPC1 at 143.048123 km/h"), []) == []


def test_moving_the_computed_value_fails_the_page():
    (moved,) = unbound(page("LPC₁ lies at 143.05 km/h.", "print(v)", "LPC1 at 143.061 km/h"), [])
    assert moved.text == "143.05"


def test_inputs_units_and_the_allowed_numbers_bind_too():
    assert unbound(page("Stepped every 0.05 km/h from a 4 mm kick.", "ramp(0.05, kick=4e-3)", ""), []) == []
    assert unbound(page("Within 0.2 % of the amplitude.", "print(f)", "fraction 0.002"), []) == []
    assert unbound(page("The paper's 143.04812 km/h.", "", ""), ["143.04812"]) == []
    assert [q.text for q in unbound(page("Ours near the paper's: 143.05 km/h.", "", ""), ["143.04812"])] == ["143.05"]
    assert [q.text for q in unbound(page("A sign: −0.25 mm.", "print(x)", "x = 0.25"), [])] == ["−0.25"]


def test_counts_of_computed_things_are_quoted_and_references_are_not():
    texts = [q.text for q in quoted_numbers("59 of 67 steps settled; eq.(27), §5.1, Table 2, chapter 5, "
                                            "section 7 and 1883 are not numbers of the page; nor is 3 mm")]
    assert texts == ["59", "67"]


def test_code_roles_links_and_math_integers_are_not_prose():
    text = ("`type_b(0.35)` {cite:p}`swift1984` [page](a1.2.ipynb) {term}`LPC₂ <LPC>` $x_1 + 2y$ "
            "$\\lambda'(0) \\approx 9.03$ and 2·10⁻⁴, 10⁻⁵, 1e-5")
    assert [q.text for q in quoted_numbers(text)] == ["9.03", "2·10⁻⁴", "10⁻⁵", "1e-5"]


def test_an_asserted_number_binds_nothing():
    assert [q.text for q in unbound(page("The bubble is 0.58 km/h wide.", "assert round(w, 2) == 0.58", ""), [])] \
        == ["0.58"]


def test_a_change_of_unit_binds_only_where_the_quoted_unit_names_it():
    assert unbound(page("A kick of 0.5 mm.", "print(kick)", "kick 0.0005"), []) == []
    assert [q.text for q in unbound(page("It took 0.5 s.", "print(kick)", "kick 0.0005"), [])] == ["0.5"]
    assert [q.text for q in unbound(page("Within 0.2 of it.", "print(f)", "fraction 0.002"), [])] == ["0.2"]


def test_directive_bodies_are_prose_and_code_blocks_are_not():
    text = "```{exercise} Two folds at 1.25\n:label: ex-1\n\nFind 3.5 km/h.\n```\n```python\nx = 7.25\n```\n"
    assert [q.text for q in quoted_numbers(text)] == ["1.25", "3.5"]


def test_powers_of_ten_print_as_numbers():
    assert unbound(page("Shown as ≫10⁶ and 2·10⁻⁴.", "print(x)", "≫10⁶, 2.1e-04"), []) == []
