"""Where the validation finds the FMUs, scenes and references, and writes the page."""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FMU = ROOT / "target" / "fmu"
CASES = ROOT / "cases"
MPLDD = ROOT / "target" / "release" / "mpldd"
DOCS = ROOT / "docs"
PLOTS = DOCS / "validation"
REFERENCE = ROOT.parent / "shared" / "reference" / "hysing"
