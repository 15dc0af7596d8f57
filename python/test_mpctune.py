"""The Python module against the program: the same reports, the same errors (unittest).

Run: MPCTUNE=build/ci/cli/mpctune PYTHONPATH=build/ci/python python3 python/test_mpctune.py
"""
import json
import os
import subprocess
import sys
import unittest

import numpy

import mpctune

EXE = os.environ["MPCTUNE"]
SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLE = os.path.join(SOURCE, "examples", "hdct_1to3_upshift.yaml")


def program(*args):
    """The program's JSON report and exit code."""
    run = subprocess.run([EXE, *args, "--json", "-"], capture_output=True, text=True, check=False)
    return (json.loads(run.stdout) if run.stdout else None), run.returncode, run.stderr


class Reports(unittest.TestCase):
    def test_tune_equals_the_program(self):
        report = mpctune.tune(EXAMPLE)
        expected, code, _ = program("tune", EXAMPLE)
        self.assertEqual(code, 0)
        for key in expected:
            self.assertEqual(report[key], expected[key], key)
        self.assertEqual(report["verdict"], "pass")

    def test_every_command(self):
        config = mpctune.load_config(EXAMPLE)
        self.assertEqual(config.name, "hdct_sync")
        self.assertEqual(mpctune.design(config)["ackermann"], program("design", EXAMPLE)[0]["ackermann"])
        simulated = mpctune.simulate(config)
        self.assertEqual(simulated["simulation"], program("sim", EXAMPLE)[0]["simulation"])
        table2 = os.path.join(SOURCE, "examples", "paper_table2.yaml")
        verified, code, _ = program("verify", table2)
        self.assertEqual(mpctune.verify(table2)["exit_code"], code)
        self.assertEqual(mpctune.verify(table2)["mpc"], verified["mpc"])

    def test_traces_are_numpy_arrays(self):
        report = mpctune.simulate(EXAMPLE)
        nominal = report["traces"]["nominal"]
        self.assertIsInstance(nominal["t_s"], numpy.ndarray)
        self.assertEqual(len(nominal["t_s"]), len(nominal["output"]))
        self.assertEqual(report["traces_units"], "rpm")
        metrics = report["simulation"]["scenarios"][0]
        self.assertEqual(float(numpy.max(numpy.abs(nominal["torque_Nm"]))), metrics["peak_torque_Nm"])

    def test_a_dict_and_set(self):
        config = {
            "name": "hdct_sync",
            "plant": {"inertia": 0.0192, "damping": 0.0011, "sample_time_s": 0.01},
            "shift": {"motor_speed_rpm": 3058, "from_ratio": 27.806, "to_ratio": 10.318, "sync_tolerance_rpm": 50},
            "spec": {"overshoot": 0.15, "settling_time_s": 0.4, "settling_band_rpm": 50, "settling_rule": "envelope"},
            "mpc": {"prediction_horizon": 6},
            "observer": {"gain": 2.0},
            "simulation": {"scenarios": [{"name": "nominal"}, {"name": "disturbed", "disturbance": "paper"},
                                         {"name": "compensated", "disturbance": "paper", "observer": True}]},
        }
        from_dict = mpctune.tune(config)
        from_file = mpctune.tune(EXAMPLE)
        self.assertEqual(from_dict["config"], "<dict>")
        for key in ("ackermann", "weights", "mpc", "simulation"):
            self.assertEqual(from_dict[key], from_file[key], key)
        varied = mpctune.tune(mpctune.load_config(EXAMPLE, set={"spec.overshoot": 0.2}))
        expected, _, _ = program("tune", EXAMPLE, "--set", "spec.overshoot=0.2")
        self.assertEqual(varied["mpc"], expected["mpc"])

    def test_header(self):
        report = mpctune.tune(EXAMPLE, header=True)
        with open(os.path.join(SOURCE, "tests", "golden", "hdct_1to3_upshift.h"), encoding="utf-8") as f:
            self.assertEqual(report["header_text"], f.read())


class Errors(unittest.TestCase):
    def test_the_same_field_and_message_as_the_program(self):
        bad = os.path.join(SOURCE, "tests", "bad_configs", "35_negative_inertia.yaml")
        _, code, stderr = program("design", bad)
        self.assertEqual(code, 2)
        with self.assertRaises(mpctune.Error) as caught:
            mpctune.design(bad)
        e = caught.exception
        self.assertEqual("mpctune: error: " + str(e) + "\n", stderr)
        self.assertEqual((e.kind, e.field, e.value, e.line), ("invalid_input", "plant.inertia", "-0.0192", 5))
        self.assertEqual(e.file, bad)

    def test_set_errors_name_set(self):
        with self.assertRaises(mpctune.Error) as caught:
            mpctune.load_config(EXAMPLE, set={"spec.overshot": 0.2})
        self.assertEqual((caught.exception.file, caught.exception.field), ("--set", "spec.overshot"))
        with self.assertRaises(mpctune.Error) as caught:  # found by core, placed at --set
            mpctune.tune(mpctune.load_config(EXAMPLE, set={"spec.overshoot": 1.5}))
        self.assertEqual((caught.exception.file, caught.exception.field), ("--set", "spec.overshoot"))

    def test_a_study_error_is_placed(self):
        config = mpctune.load_config(EXAMPLE, set={"observer": {"gain": 9}})
        with self.assertRaises(mpctune.Error) as caught:
            mpctune.tune(config)
        self.assertEqual(caught.exception.field, "observer.gain")


if __name__ == "__main__":
    unittest.main(verbosity=2)
