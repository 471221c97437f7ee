#!/usr/bin/env python3
"""The atmosphere models' densities at 200-1000 km in one plot (docs/environment.md, "Comparing the models").

Runs `facetray atmosphere` twice at the equator on 2026-03-20 12:00 UT: on the day side at 14 h local time
(longitude 30 E, near the Harris-Priester bulge apex) and on the night side at 02 h (longitude 150 W). Writes the
two CSVs and the PNG into OUT_DIR (default docs/images). Needs matplotlib (Debian python3-matplotlib):
    /usr/bin/python3 scripts/plot_atmospheres.py [FACETRAY_EXE] [OUT_DIR]
"""
import csv
import pathlib
import subprocess
import sys

root = pathlib.Path(__file__).resolve().parent.parent
exe = sys.argv[1] if len(sys.argv) > 1 else str(root / "build" / "bin" / "facetray")
out_dir = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else root / "docs" / "images")
out_dir.mkdir(parents=True, exist_ok=True)
epoch = "2026-03-20T12:00:00"
day_models = ["exponential", "table", "harris-priester", "nrlmsise00:f107=70,f107a=70,ap=4", "nrlmsise00",
              "nrlmsise00:f107=250,f107a=250,ap=15"]
night_models = ["harris-priester", "nrlmsise00"]


def profile(lon, models, name):
    path = out_dir / name
    args = [exe, "atmosphere", "--epoch", epoch, "--altitudes", "200:1000:10", "--lat", "0", "--lon", str(lon),
            "--out", str(path)]
    for m in models:
        args += ["--atmosphere", m]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    rows = [r for r in csv.reader(l for l in path.open() if not l.startswith("#"))]
    header, data = rows[0], rows[1:]
    return {h: [float(r[k]) for r in data] for k, h in enumerate(header)}


day = profile(30, day_models, "atmospheres-day.csv")
night = profile(-150, night_models, "atmospheres-night.csv")

import matplotlib  # noqa: E402  (only the plot needs it)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

labels = {
    "exponential": "exponential (Vallado 7-4)",
    "table": "table (USSA-76 / CIRA-72)",
    "harris-priester": "Harris-Priester n=4",
    "nrlmsise00:f107=70,f107a=70,ap=4": "NRLMSISE-00 F10.7=70, Ap=4",
    "nrlmsise00": "NRLMSISE-00 F10.7=150, Ap=4",
    "nrlmsise00:f107=250,f107a=250,ap=15": "NRLMSISE-00 F10.7=250, Ap=15",
}
fig, ax = plt.subplots(figsize=(8, 6), dpi=110)
h = day["altitude_km"]
for m in day_models:
    style = "-" if m.startswith("nrlmsise00") else ("--" if m == "harris-priester" else ":")
    ax.semilogx(day[m], h, style, label=labels[m] + (" (14 h)" if m not in ("exponential", "table") else ""))
for m in night_models:
    ax.semilogx(night[m], h, "-." , label=labels[m] + " (02 h)")
ax.set_xlabel("density, kg/m^3")
ax.set_ylabel("geodetic height, km")
ax.set_title("Atmosphere models, equator, 2026-03-20 12:00 UT")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
png = out_dir / "atmospheres-200-1000km.png"
fig.savefig(png)
print("wrote", png)
