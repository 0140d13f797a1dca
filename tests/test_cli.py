"""The README's commands: run (JSON summary, CSV, recording), info, modes."""

from __future__ import annotations

import json

from vibro.ui.cli import main

REQUIRED = ("duration_s", "supply_frequency_hz", "dominant_frequency_hz", "double_amplitude_mm",
            "trough_double_amplitude_mm", "phase_deg", "current_rms_a", "current_peak_a", "force_peak_n", "force_min_n",
            "gap_min_mm", "impacts", "steady_state", "energy_balance_error")


def test_run_writes_summary_csv_and_recording(feeder_path, tmp_path, capsys):
    out = tmp_path / "out.json"
    code = main(["run", str(feeder_path), "--duration", "0.5", "--json", str(out), "--csv", str(tmp_path / "s.csv"),
                 "--save", str(tmp_path / "run.rrd"), "--set", "magnet.voltage_v=200"])
    assert code == 0
    summary = json.loads(out.read_text())
    assert all(key in summary for key in REQUIRED)
    assert summary["duration_s"] == 0.5 and summary["overrides"] == {"magnet.voltage_v": "200"}
    assert summary["supply_frequency_hz"] == 50.0
    header = (tmp_path / "s.csv").read_text().splitlines()[0]
    assert header.startswith("time_s,magnet.gap_m")
    assert (tmp_path / "run.rrd").stat().st_size > 10_000
    assert "double amplitude" in capsys.readouterr().out


def test_set_changes_the_physics(feeder_path, tmp_path):
    # A lower voltage gives a smaller amplitude (force ~ U^2 in the linear regime).
    amplitudes = []
    for volts in (230, 115):
        out = tmp_path / f"{volts}.json"
        assert main(["run", str(feeder_path), "--duration", "1", "--json", str(out), "--set", f"magnet.voltage_v={volts}"]) == 0
        amplitudes.append(json.loads(out.read_text())["double_amplitude_mm"])
    assert 3.0 < amplitudes[0] / amplitudes[1] < 5.0


def test_info_lists_settable_parameters(feeder_path, tmp_path, capsys):
    assert main(["info", str(feeder_path), "--json", str(tmp_path / "info.json")]) == 0
    text = capsys.readouterr().out
    for name in ("magnet.voltage_v", "magnet.supply", "magnet.gap_m", "magnet.pole_area_m2", "spring1", "trough"):
        assert name in text
    info = json.loads((tmp_path / "info.json").read_text())
    assert {b["name"] for b in info["bodies"]} >= {"trough", "reactive_mass"}


def test_modes_on_the_feeder(feeder_path, capsys):
    assert main(["modes", str(feeder_path)]) == 0
    text = capsys.readouterr().out
    assert "trough, along exciter axis, 52.0 Hz" in text
