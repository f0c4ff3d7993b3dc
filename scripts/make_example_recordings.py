"""Write examples/recordings/: SYNTHETIC recordings in the spellings users bring (issue 14).

Seeded realisations of the ORE B176 low-quality spectrum (wavelengths 1-50 m), in millimetres.
They are not measured data; they exist so that the examples of docs/assess.md run in the tests
(tests/test_docs_assess.py) on files that look like real ones:

* ``line7_down.csv``: semicolons, decimal commas, chainage in km FALLING (the down direction),
  two channels (left and right rail), a stretch without data (empty fields), 0.25 m spacing;
* ``sections.csv``: a section column, chainage in m, one channel, a constant line speed per
  section in km/h;
* ``coarse_1m.tsv``: tab-separated, no header, 1 m spacing, mm (columns given on the command line);
* ``ramp.csv``: a line speed that varies along the section (braking from 100 to 80 km/h over
  200 m, recorded to 0.1 km/h), followed by ``wrdyn profile`` and ``wrdyn assess``;
* ``car_export.txt``: a recording car's text export, columns aligned by runs of spaces (leading
  spaces, no delimiter character), units in brackets in the header, chainage in km, two channels,
  a stretch of ``NaN`` in the left channel, 0.25 m spacing.

Run: python scripts/make_example_recordings.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from wrdyn.excitations import RandomProfile
from wrdyn.spectra import get_spectrum

OUT = Path(__file__).resolve().parents[1] / "examples" / "recordings"


def _mm(length_m: float, step_m: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    psd = get_spectrum("low").psd_rad
    prof = RandomProfile(psd, length_m, 2 * math.pi / 50.0, 2 * math.pi / 1.0, seed=seed)
    x = np.arange(0.0, length_m + step_m / 2, step_m)
    return x, np.round(1e3 * prof.eta(x), 3)


def _decimal_comma(v: float, digits: int) -> str:
    return f"{v:.{digits}f}".replace(".", ",")


def line7_down() -> str:
    x, left = _mm(300.0, 0.25, 21)
    _, right = _mm(300.0, 0.25, 22)
    chain_km = 12.5 - x / 1000.0  # falling: running from km 12.5 towards km 12.2
    lines = [
        "# SYNTHETIC (scripts/make_example_recordings.py); line 7, down direction",
        "Chainage [km];Left_mm;Right_mm",
    ]
    for i, (c, a, b) in enumerate(zip(chain_km, left, right, strict=True)):
        gap = 480 <= i < 500  # 5 m without data
        fields = [
            _decimal_comma(c, 5),
            "" if gap else _decimal_comma(a, 3),
            "" if gap else _decimal_comma(b, 3),
        ]
        lines.append(";".join(fields))
    return "\n".join(lines) + "\n"


def sections() -> str:
    lines = [
        "# SYNTHETIC (scripts/make_example_recordings.py)",
        "section,position_m,irregularity_mm,speed_kmh",
    ]
    for name, seed, start, kmh in (("A1", 31, 0.0, 120), ("A2", 32, 200.0, 80)):
        x, v = _mm(200.0, 0.25, seed)
        lines += [f"{name},{start + a:.2f},{b:.3f},{kmh}" for a, b in zip(x, v, strict=True)]
    return "\n".join(lines) + "\n"


def coarse() -> str:
    x, v = _mm(400.0, 1.0, 41)
    return "".join(f"{4711}\t{a:.1f}\t{b:.3f}\n" for a, b in zip(x, v, strict=True))


def ramp() -> str:
    x, v = _mm(200.0, 0.25, 51)
    kmh = np.round(100.0 - 20.0 * x / 200.0, 1)
    lines = [
        "# SYNTHETIC (scripts/make_example_recordings.py); braking",
        "position_m,irregularity_mm,speed_kmh",
    ]
    lines += [f"{a:.2f},{b:.3f},{c:.1f}" for a, b, c in zip(x, v, kmh, strict=True)]
    return "\n".join(lines) + "\n"


def car_export() -> str:
    x, left = _mm(250.0, 0.25, 61)
    _, right = _mm(250.0, 0.25, 62)
    lines = [
        "# SYNTHETIC (scripts/make_example_recordings.py); recording car export, line 9",
        "# columns aligned with spaces",
        f"{'Chainage [km]':>15}{'Left [mm]':>14}{'Right [mm]':>14}",
    ]
    for i, (c, a, b) in enumerate(zip(3.2 + x / 1000.0, left, right, strict=True)):
        a_text = "NaN" if 600 <= i < 612 else f"{a:.3f}"  # 3 m without the left channel
        lines.append(f"{c:>15.5f}{a_text:>14}{b:>14.3f}")
    return "\n".join(lines) + "\n"


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for name, text in (
        ("line7_down.csv", line7_down()),
        ("sections.csv", sections()),
        ("coarse_1m.tsv", coarse()),
        ("ramp.csv", ramp()),
        ("car_export.txt", car_export()),
    ):
        (OUT / name).write_text(text)
        print(f"wrote {OUT / name} ({text.count(chr(10))} lines)")


if __name__ == "__main__":
    main()
