"""Task space of issue 21: which lifts the default model answers, over trunk
flexion x hand distance, for a few hand loads and three subjects (the
reference man, a 50 kg woman, a 100 kg man).  Each task is one
spinemech.analyze; its class: answered with the prescribed posture held,
answered with an adjusted posture (a vertebra released, docs/model.md
section 8), refused (a level's muscles lack the moment or the posture would
depart beyond its bound), or no convergence.  "S" marks an answered task
beyond the subject's trunk extension strength criterion (docs/model.md
section 8.5), "!" a task within it that got no answer (the net external
moment a refusal reports: the task's, in its prescribed posture)."""

import numpy as np
from matplotlib.colors import ListedColormap

from common import plt, save, spinemech, stamp

FILENAME = "task_space.png"
TRUNK_DEG = (0, 5, 10, 15, 20, 25, 30, 45, 60, 75, 90)
DISTANCES_MM = (None, 200, 300, 400, 500, 600)  # None: the arms hang
LOADS_N = (50, 150, 250)
# (label, body mass kg, height cm, sex, strength criterion N m: lib/subject.h)
SUBJECTS = (("reference man, 74 kg 177 cm", 74.0, 177.0, "male", 200.0),
            ("woman, 50 kg 160 cm", 50.0, 160.0, "female", 100.0),
            ("man, 100 kg 190 cm", 100.0, 190.0, "male", 100.0 * 200.0 / 74.0))
CLASSES = ("answered", "answered, posture adjusted", "refused", "no convergence")
COLORS = ("#4daf4a", "#ffd92f", "#e41a1c", "0.2")
ADJUSTED_DEG = 1e-6


def classify(options):
    """(class index, net external moment at L5-S1 or NaN) of one task."""
    try:
        r = spinemech.analyze(**options)
    except spinemech.SpinemechError as exc:
        # the error code, not the message's words: a released run that stops
        # settling is no_convergence ("... does not settle"); the moment is
        # the task's in its prescribed posture (docs/model.md section 9)
        moment = exc.external_moment_Nm
        return (3 if exc.error_code == "no_convergence" else 2,
                np.nan if moment is None else moment)
    departure = max(abs(l.rotation_deviation_deg) for l in r.level_residuals)
    moment = r.disc("L5-S1").external_moment_Nm
    return (1 if departure > ADJUSTED_DEG else 0), moment


def panel(mass, height, sex, load):
    grid = np.zeros((len(TRUNK_DEG), len(DISTANCES_MM)))
    moment = np.full(grid.shape, np.nan)
    for i, trunk in enumerate(TRUNK_DEG):
        for j, distance in enumerate(DISTANCES_MM):
            options = dict(trunk_flexion=trunk, hand_load=load, body_mass=mass,
                           body_height=height, sex=sex)
            if distance is not None:
                options["hand_distance"] = distance
            grid[i, j], moment[i, j] = classify(options)
    return grid, moment


def main():
    cmap = ListedColormap(COLORS)
    fig, axes = plt.subplots(len(SUBJECTS), len(LOADS_N), figsize=(11, 10), sharex=True,
                             sharey=True)
    counts = np.zeros(len(CLASSES), dtype=int)
    for row, (label, mass, height, sex, strength) in enumerate(SUBJECTS):
        for col, load in enumerate(LOADS_N):
            ax = axes[row][col]
            grid, moment = panel(mass, height, sex, load)
            for k in range(len(CLASSES)):
                counts[k] += int((grid == k).sum())
            ax.grid(False)
            ax.pcolormesh(np.arange(len(DISTANCES_MM)), np.arange(len(TRUNK_DEG)), grid,
                          cmap=cmap, vmin=-0.5, vmax=len(CLASSES) - 0.5, shading="nearest",
                          edgecolors="white", linewidth=0.5)
            beyond = np.where(np.isnan(moment), np.inf, moment) > strength
            for i, j in zip(*np.nonzero(beyond & (grid < 2))):
                ax.text(j, i, "S", ha="center", va="center", fontsize=6)
            for i, j in zip(*np.nonzero(~beyond & (grid >= 2))):
                ax.text(j, i, "!", ha="center", va="center", fontsize=7, color="white")
            ax.set_title("%s, %g N" % (label, load), fontsize=8)
            ax.set_xticks(range(len(DISTANCES_MM)))
            ax.set_xticklabels(["hang" if d is None else str(d) for d in DISTANCES_MM])
            ax.set_yticks(range(len(TRUNK_DEG)))
            ax.set_yticklabels([str(t) for t in TRUNK_DEG])
            if row == len(SUBJECTS) - 1:
                ax.set_xlabel("hand distance in front of L5-S1 (mm)")
            if col == 0:
                ax.set_ylabel("trunk flexion (deg)")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in COLORS]
    fig.legend(handles, ["%s (%d)" % (c, n) for c, n in zip(CLASSES, counts)], loc="lower center",
               ncol=4, fontsize=8)
    fig.suptitle("Task space of the default model (spinemech.analyze, default options); "
                 "S: answered beyond the subject's strength criterion; "
                 "!: no answer within it", fontsize=10)
    stamp(fig)
    save(fig, FILENAME)
    print("task space: " + ", ".join("%s %d" % (c, n) for c, n in zip(CLASSES, counts)))


if __name__ == "__main__":
    main()
