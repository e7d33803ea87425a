"""The page of make perf (scripts/perf.py) without a run: from profile rows
as `mpldd profile --csv` writes them, the speed-up, the fitted power of the
cost against N and the bandwidth estimate come out as computed by hand."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))

import perf  # noqa: E402

STAGES = {f"{s}_ms": 1.0 for s in perf.STAGES}


def row(points, threads, ms):
    return {"points": points, "boundary_points": 10, "steps": 10, "threads": threads,
            "point_steps_per_s": points / (ms * 1e-3), "ms_per_step": ms, "ppe_iterations": 5.0,
            "viscous_iterations": 6.0, "setups": 1, "setup_ms": 30.0,
            "peak_bytes_per_point": 2000, "ppe_nonzeros": 27 * points, **STAGES,
            "pressure_ms": 50.0}


def test_the_page_from_profile_rows(tmp_path, monkeypatch):
    monkeypatch.setattr(perf, "DOCS", tmp_path)
    monkeypatch.setattr(perf, "PLOTS", tmp_path / "performance")
    perf.PLOTS.mkdir()
    # Cost ∝ N^1.2 on two threads; one thread 1.6× slower.
    rows = []
    for n in (1e4, 1e5, 1e6):
        ms = 50.0 * (n / 1e4) ** 1.2
        rows += [row(n, 1, 1.6 * ms), row(n, 2, ms)]
    perf.write_page(rows, 12.5, [], [], "abc1234", "885ca34", 60.0)
    text = (tmp_path / "performance.md").read_text()
    assert "commit abc1234" in text
    assert "10000 points 1.60×" in text
    assert "a fitted power of 1.20 from 10000 to 1000000 points" in text
    # One iteration at 10⁴ points: 8 × (12 × 27e4 + 16e4) + 160e4 bytes.
    moved = 8 * (12 * 27e4 + 16e4) + 160e4
    assert perf.pressure_bytes_per_iteration(1e4, 27e4) == moved
    assert f"| {moved / 1e6:.1f} |" in text
    assert (tmp_path / "performance" / "cost_against_points.png").stat().st_size > 0
