format: jb-book
root: book/index
parts:
- caption: The paper, section by section
  chapters:
  - file: book/01_introduction
  - file: book/02_model
  - file: book/toy_model
  - file: book/03_hopf
  - file: book/04_conicity
  - file: book/05_cycles
  - file: book/05b_codim2
  - file: book/06_conclusions
  - file: book/your_own_model
  - file: book/beyond_the_paper
  - file: book/beyond_asymmetric_wear
- caption: Around the paper
  chapters:
  - file: book/explorer
  - file: book/recovering_table1
  - file: book/table1_soft_directions
  - file: book/errata
  - file: book/performance
  - file: book/reproduction_report
- caption: Reference
  chapters:
  - file: book/glossary
  - file: book/notation
  - file: book/bibliography
  - file: book/extending
  - file: book/api
