"""Progress of a continuation, shown by tqdm in a terminal or a notebook.

``ProgressBar`` is what the loop's ``progress`` argument takes: an object with ``update(u, found)``, called for
each accepted point with the special points found in its step, and ``close()``.  It reads no environment
(the wheelset's edge decides whether bars are shown).
"""
from __future__ import annotations

__all__ = ["ProgressBar"]


class ProgressBar:
    """A tqdm bar over the points of a continuation, with the position and the special points found so far.

    It appears only once a continuation has run for ``delay`` seconds, so short ones stay silent.  When the
    continuation ends, however far it got, the bar is set to its end before closing: tqdm's notebook bar turns
    red when closed short of its total, and an ordinary end must not look like an error.
    """

    def __init__(self, total: int, describe, description: str = "continuation", delay: float = 1.0):
        from tqdm.auto import tqdm

        self.bar = tqdm(total=total, desc=description, leave=False, dynamic_ncols=True, delay=delay)
        self.describe = describe
        self.found: list[str] = []

    def update(self, u, found=()) -> None:
        """One more accepted point at ``u``, with the special points ``found`` in its step."""
        self.found += [str(s.kind) for s in found]
        tail = f" | {' '.join(self.found)}" if self.found else ""
        self.bar.set_postfix_str(self.describe(u) + tail, refresh=False)
        self.bar.update(1)

    def close(self) -> None:
        """The continuation ended: the bar shows it complete, then goes."""
        self.bar.total = self.bar.n
        self.bar.refresh()
        self.bar.close()
