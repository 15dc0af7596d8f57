"""Tunes the paper's 1->3 upshift from Python and plots its simulated scenarios with matplotlib.

    PYTHONPATH=<where mpctune's module is> python3 examples/python/tune_paper.py [FIGURE.png]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # a file, no window
import matplotlib.pyplot as plt  # noqa: E402

import mpctune  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
config = mpctune.load_config(os.path.join(HERE, "..", "hdct_1to3_upshift.yaml"))
report = mpctune.tune(config)
print(f"{config.name}: {report['verdict']}, Np = {report['mpc']['prediction_horizon']}, "
      f"Q = {report['weights']['Q']}, Kx = {report['mpc']['Kx']}, Ky = {report['mpc']['Ky']}")
for scenario in report["simulation"]["scenarios"]:
    print(f"  {scenario['name']}: overshoot {scenario['overshoot']:.4f}, settling {scenario['settling_time_s']} s, "
          f"peak torque {scenario['peak_torque_Nm']:.2f} N m")

figure, (speed, torque) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
for name, trace in report["traces"].items():
    speed.plot(trace["t_s"], trace["output"], label=name)
    torque.plot(trace["t_s"], trace["torque_Nm"], label=name)
nominal = report["traces"]["nominal"]
speed.plot(nominal["t_s"], nominal["target"], "k--", linewidth=0.8, label="target")
speed.set_ylabel(f"speed [{report['traces_units']}]")
torque.set_ylabel("torque [N m]")
torque.set_xlabel("time [s]")
speed.legend()
speed.set_title(f"{config.name}: {report['verdict']}")
out = sys.argv[1] if len(sys.argv) > 1 else "tune_paper.png"
figure.savefig(out, dpi=80)
print(f"wrote {out}")
sys.exit(0 if report["verdict"] == "pass" else 1)
