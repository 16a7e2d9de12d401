#!/usr/bin/env python3
"""Validate the bundled samples and the files the tool writes against docs/schemas/.

    validate_formats.py --source ROOT [--tool build/apps/superclothoid] [--work DIR]

Every .json under ROOT/samples is validated against the schema of its format (a trajectory
has "frames", a curves file "curves", a sketch "strokes", a scene "rods" or "sketch").
With --tool, `fit`, `simulate` and `animate --no-video` run on the samples into a
temporary folder and the curves.json, trajectory.json and scene.json they write are
validated too. The scene.json that animate writes is a complete plain scene, as the formats
promise: `simulate` on it reproduces animate's trajectory.json, and animate on it writes the
same scene.json again. Last, small scenes on which the schema and the reader must agree
(accepted by both, or refused by both with a message naming the key) check the scene rules:
unknown keys refused, "comment" allowed everywhere, the forms of "ground" and "gust". Exit
status 1 with one line per mismatch (file: JSON path: message) when anything does not match.
"""

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

try:
    import jsonschema
except ImportError:
    sys.exit("validate_formats.py: the Python module jsonschema is missing "
             "(Debian: python3-jsonschema; scripts/setup installs it)")

FORMATS = ("scene", "sketch", "curves", "trajectory")
MAX_REPORTED_PER_FILE = 5  # a trajectory repeats one mistake in every frame
# simulate on the scene.json animate wrote against animate's own trajectory.json, m: the file
# carries every number to round-trip precision, so the run is the same (measured 0).
REPRODUCE_TOL = 1e-12
# Short runs: the formats are under test here, not the motion.
SHORT_ANIMATE = ("--no-video", "-q", "--duration", "0.1", "--fps", "10")
ANIMATE_SAMPLES = ("cat/cat.svg", "drawings/flower.svg", "drawings/tree.svg", "drawings/face.svg",
                   "sketches/strokes.json", "ball/scene.json", "ball/slippery.json",
                   "cantilever/scene.json", "cat/scene.json", "flowers/scene.json",
                   "grass/scene.json", "hair/scene.json", "hair_on_table/scene.json",
                   "pendulum/scene.json",
                   "rope/scene.json", "slope/scene.json", "statuette/scene.json",
                   "photos/chelsea.json")


def load_schemas(schema_dir):
    validators = {}
    for name in FORMATS:
        path = schema_dir / f"{name}.schema.json"
        schema = json.loads(path.read_text())
        jsonschema.Draft202012Validator.check_schema(schema)
        validators[name] = jsonschema.Draft202012Validator(schema)
    return validators


def classify(document):
    """The format of a parsed JSON document, by its top-level keys (None if unknown)."""
    if not isinstance(document, dict):
        return None
    if "frames" in document:
        return "trajectory"
    if "curves" in document:
        return "curves"
    if "strokes" in document:
        return "sketch"
    if "rods" in document or "sketch" in document:
        return "scene"
    return None


def json_path(error):
    path = "$"
    for part in error.absolute_path:
        path += f"[{part}]" if isinstance(part, int) else f".{part}"
    return path


def best_message(error):
    # anyOf/oneOf/if-then errors hide the useful part in their context: report the deepest.
    best = jsonschema.exceptions.best_match([error])
    return best.message if best is not None else error.message


class Checker:
    def __init__(self, validators, root):
        self.validators = validators
        self.root = root
        self.failures = []
        self.checked = 0

    def name(self, path):
        try:
            return str(path.relative_to(self.root))
        except ValueError:
            return str(path)

    def check(self, path, expected=None):
        try:
            document = json.loads(path.read_text())
        except (OSError, ValueError) as e:
            self.failures.append(f"{self.name(path)}: cannot read JSON: {e}")
            return
        kind = classify(document)
        if kind is None:
            self.failures.append(f"{self.name(path)}: not a scene, sketch, curves file or trajectory")
            return
        if expected is not None and kind != expected:
            self.failures.append(f"{self.name(path)}: expected a {expected}, looks like a {kind}")
            return
        errors = sorted(self.validators[kind].iter_errors(document), key=lambda e: list(e.absolute_path))
        for error in errors[:MAX_REPORTED_PER_FILE]:
            self.failures.append(f"{self.name(path)}: {json_path(error)}: {best_message(error)} "
                                 f"({kind}.schema.json)")
        if len(errors) > MAX_REPORTED_PER_FILE:
            self.failures.append(f"{self.name(path)}: ... and {len(errors) - MAX_REPORTED_PER_FILE} more")
        self.checked += 1


def run(tool, *args):
    result = subprocess.run([str(tool), *map(str, args)], capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"superclothoid {' '.join(map(str, args))} exited with "
                           f"{result.returncode}: {result.stderr.strip()}")


def max_point_difference(a, b):
    """Largest coordinate difference between the frames of two trajectories (inf if their
    frames, times or rods differ)."""
    if len(a["frames"]) != len(b["frames"]):
        return float("inf")
    worst = 0.0
    for fa, fb in zip(a["frames"], b["frames"]):
        if fa["t"] != fb["t"] or len(fa["rods"]) != len(fb["rods"]):
            return float("inf")
        for ra, rb in zip(fa["rods"], fb["rods"]):
            if ra["name"] != rb["name"] or len(ra["points"]) != len(rb["points"]):
                return float("inf")
            for pa, pb in zip(ra["points"], rb["points"]):
                worst = max(worst, abs(pa[0] - pb[0]), abs(pa[1] - pb[1]))
    return worst


def resolved_photo(trajectory, folder):
    """The trajectory with its photo's files (named relative to its folder) as absolute paths,
    so that two trajectories in different folders compare equal."""
    photo = trajectory.get("scene", {}).get("render", {}) or {}
    photo = photo.get("photo")
    if photo:
        for key in ("image", "clean_plate"):
            if key in photo:
                photo[key] = str((folder / photo[key]).resolve())
    return trajectory


def check_written_scenes(tool, checker, samples, work):
    """animate on each sample writes scene.json: it validates, simulate on it reproduces the
    run, and animate on it writes the same scene again (write -> read -> write)."""
    for sample in ANIMATE_SAMPLES:
        name = sample.replace("/", "_").rsplit(".", 1)[0]
        out, again = work / "animate" / name, work / "animate" / (name + ".again")
        rerun = work / "animate" / (name + ".resimulated.json")
        try:
            run(tool, "animate", samples / sample, "-o", out, *SHORT_ANIMATE)
            checker.check(out / "scene.json", "scene")
            checker.check(out / "trajectory.json", "trajectory")
            run(tool, "simulate", out / "scene.json", "-o", rerun, "-k", "48", "-q")
            run(tool, "animate", out / "scene.json", "-o", again, *SHORT_ANIMATE)
        except RuntimeError as e:
            checker.failures.append(str(e))
            continue
        first = resolved_photo(json.loads((out / "trajectory.json").read_text()), out)
        second = resolved_photo(json.loads(rerun.read_text()), rerun.parent)
        difference = max_point_difference(first, second)
        if difference > REPRODUCE_TOL or first["scene"] != second["scene"]:
            checker.failures.append(f"{sample}: simulate on the scene.json animate wrote does not "
                                    f"reproduce its trajectory (max difference {difference} m)")
        if (out / "scene.json").read_text() != (again / "scene.json").read_text():
            checker.failures.append(f"{sample}: animate on the scene.json it wrote writes another "
                                    f"scene.json ({again / 'scene.json'})")


def agreement_cases(root):
    """(name, command, scene, accepted, text the error must contain). Each scene must be valid
    against the schema exactly when the tool accepts it."""
    rod = {"points": [[0.0, 1.0], [0.3, 1.0]], "elements": 2, "material": {"EI": 0.001, "rhoS": 0.01}}
    sketch = str(root / "samples" / "sketches" / "strokes.json")
    everywhere = {
        "comment": "a comment is allowed in every object",
        "rods": [{**rod, "comment": "c", "material": {"comment": "c", "EI": 0.01},
                  "left_end": {"comment": "c", "angle": {"comment": "c",
                                                          "sine": {"comment": "c", "amplitude": 0.1,
                                                                   "frequency": 1.0}}}}],
        "forces": [{"comment": "c", "rod": "rod0", "s": 0.3, "force": [0.0, -0.01]}],
        "constraints": [{"comment": "c", "type": "angle", "rod": "rod0", "s": "end"}],
        "ground": {"comment": "c", "y": 0.0},
        "obstacles": [{"comment": "c", "type": "circle", "center": [0.5, 0.2], "radius": 0.05}],
        "contact": {"comment": "c", "margin": 0.002},
        "inverse_statics": {"comment": "c", "safety": 2.0},
        "render": {"comment": "c", "style": {"rod_width": 3}},
    }
    style = {"background_color": "#ffffff", "ground_color": "#8c785f", "obstacle_color": "#737380c0",
             "rod_width": 3, "segment_width": 2, "comb_scale": 1500}
    simulate, animate = "simulate", "animate"
    return [
        ("ground-number", simulate, {"rods": [rod], "ground": 0.0}, True, ""),
        ("ground-false", simulate, {"rods": [rod], "ground": False}, True, ""),
        ("ground-object-y-default", simulate, {"rods": [rod], "ground": {"friction": 0.3}}, True, ""),
        ("ground-true", simulate, {"rods": [rod], "ground": True}, False, "$.ground"),
        ("comment-everywhere", simulate, everywhere, True, ""),
        ("schema-key", simulate, {"$schema": "../docs/schemas/scene.schema.json", "rods": [rod]}, True, ""),
        ("style-keys", simulate, {"rods": [rod], "render": {"style": style}}, True, ""),
        ("half-plane-alias", simulate,
         {"rods": [rod], "obstacles": [{"type": "half-plane", "point": [0, 0], "normal": [0, 1]}]}, True, ""),
        ("unknown-top-level-key", simulate, {"rods": [rod], "wibble": "x"}, False,
         'unknown key "wibble"'),
        ("integrator-semi-implicit", simulate, {"rods": [rod], "integrator": "semi-implicit"}, True, ""),
        ("unknown-integrator", simulate, {"rods": [rod], "integrator": "x"}, False,
         "unknown integrator 'x'"),
        ("adaptive-tolerance", simulate, {"rods": [rod], "adaptive": {"tolerance": 1e-4}}, True, ""),
        ("misspelt-top-level-key", simulate, {"rods": [rod], "gravty": [0, -9.81]}, False,
         'did you mean "gravity"'),
        ("misspelt-material-key", simulate, {"rods": [{**rod, "material": {"dampnig": 0.1}}]}, False,
         '$.rods[0].material: unknown key "dampnig"; did you mean "damping"'),
        ("loop-with-s", simulate,
         {"rods": [rod], "constraints": [{"type": "loop", "rod": "rod0", "s": 0.1}]}, False,
         '$.constraints[0]: unknown key "s"'),
        ("gust-force-with-s", simulate,
         {"rods": [rod], "forces": [{"type": "gust", "rod": "rod0", "s": 0.1, "force": [1, 0]}]}, False,
         '$.forces[0]: unknown key "s"'),
        ("point-force-without-s", simulate,
         {"rods": [rod], "forces": [{"rod": "rod0", "force": [0, -1]}]}, False, "$.forces[0]"),
        ("unknown-style-key", simulate, {"rods": [rod], "render": {"style": {"rod_colour": "#000000"}}},
         False, 'unknown key "rod_colour"'),
        ("style-colour-not-hex", simulate, {"rods": [rod], "render": {"style": {"ground_color": "brown"}}},
         False, "$.render.style.ground_color"),
        ("style-width-zero", simulate, {"rods": [rod], "render": {"style": {"rod_width": 0}}},
         False, "$.render.style.rod_width"),
        ("clamp-without-stroke", simulate, {"rods": [{**rod, "clamp": "first"}]}, False,
         'unknown key "clamp"'),
        ("rod-without-material", simulate, {"rods": [{"points": [[0, 1], [0.3, 1]]}]}, False,
         'missing required field "material"'),
        ("curve-and-points", simulate,
         {"rods": [{**rod, "curve": {"model": "clothoid", "r0": [0, 0], "theta0": 0,
                                     "lengths": [0.1], "kappa": [0, 0]}}]}, False,
         'not both "curve" and "points"'),
        ("stiffness-past-the-limit", simulate, {"rods": [{**rod, "material": {"EI": 1e308}}]}, False,
         "$.rods[0].material.EI"),
        ("elements-past-the-limit", simulate, {"rods": [{**rod, "elements": 501}]}, False,
         "--max-elements"),
        ("gust-true", animate, {"rods": [rod], "gust": True}, True, ""),
        ("gust-false", animate, {"rods": [rod], "gust": False}, True, ""),
        ("gust-misspelt-key", animate, {"rods": [rod], "gust": {"strenght": 1.0}}, False,
         'did you mean "strength"'),
        ("stroke-rod-with-clamp", animate, {"sketch": sketch, "rods": [{"stroke": 0, "clamp": "last"}]},
         True, ""),
        ("stroke-rod-with-points", animate,
         {"sketch": sketch, "rods": [{"stroke": 0, "points": [[0, 0], [1, 0]]}]}, False,
         'unknown key "points"'),
        ("defaults-misspelt-key", animate, {"sketch": sketch, "defaults": {"materal": {}}}, False,
         '$.defaults: unknown key "materal"; did you mean "material"'),
        ("fit-without-tolerance", animate, {"sketch": sketch, "fit": {}}, False, "$.fit"),
    ]


def check_agreement(tool, checker, root, work):
    """The schema and the reader accept and refuse the same scenes."""
    folder = work / "agreement"
    folder.mkdir(parents=True, exist_ok=True)
    validator = checker.validators["scene"]
    for name, command, scene, accepted, message in agreement_cases(root):
        path = folder / f"{name}.json"
        path.write_text(json.dumps(scene, indent=1) + "\n")
        errors = list(validator.iter_errors(scene))
        if accepted and errors:
            checker.failures.append(f"agreement/{name}: the reader takes it, the schema refuses it: "
                                    f"{json_path(errors[0])}: {best_message(errors[0])}")
        if not accepted and not errors:
            checker.failures.append(f"agreement/{name}: the reader refuses it, the schema takes it")
        if command == "simulate":
            args = ("simulate", path, "-o", folder / f"{name}.trajectory.json", "--duration", "0.01", "-q")
        else:
            args = ("animate", path, "-o", folder / name, "--no-video", "-q", "--duration", "0.01",
                    "--fps", "10")
        result = subprocess.run([str(tool), *map(str, args)], capture_output=True, text=True)
        stderr = result.stderr.strip()
        if accepted and result.returncode != 0:
            checker.failures.append(f"agreement/{name}: {command} refuses it: {stderr}")
        if not accepted and (result.returncode != 2 or message not in stderr):
            checker.failures.append(f"agreement/{name}: expected {command} to exit with 2 and a "
                                    f"message containing '{message}', got {result.returncode}: {stderr}")
        checker.checked += 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", required=True, type=pathlib.Path, help="repository root")
    parser.add_argument("--tool", type=pathlib.Path, help="the superclothoid binary")
    parser.add_argument("--work", type=pathlib.Path, help="folder for the tool's outputs (default: a temporary one)")
    args = parser.parse_args()

    root = args.source.resolve()
    checker = Checker(load_schemas(root / "docs" / "schemas"), root)

    samples = sorted((root / "samples").rglob("*.json"))
    for path in samples:
        checker.check(path)
    if not samples:
        checker.failures.append("samples/: no .json files found")

    if args.tool:
        with tempfile.TemporaryDirectory(prefix="schema-test-") as tmp:
            work = args.work.resolve() if args.work else pathlib.Path(tmp)
            work.mkdir(parents=True, exist_ok=True)
            s = root / "samples"
            # (what to run, the files it writes and their formats)
            jobs = [
                (("fit", s / "sketches/cat.svg", "-o", work / "cat.curves.json"),
                 [(work / "cat.curves.json", "curves")]),
                (("fit", s / "sketches/strokes.json", "-o", work / "strokes.curves.json", "--model", "arcs"),
                 [(work / "strokes.curves.json", "curves")]),
                (("simulate", s / "ball/scene.json", "-o", work / "ball.trajectory.json", "--duration", "0.05"),
                 [(work / "ball.trajectory.json", "trajectory")]),
                (("simulate", s / "slope/scene.json", "-o", work / "slope.trajectory.json", "--duration", "0.05"),
                 [(work / "slope.trajectory.json", "trajectory")]),
            ]
            for command, outputs in jobs:
                try:
                    run(args.tool, *command)
                except RuntimeError as e:
                    checker.failures.append(str(e))
                    continue
                for path, kind in outputs:
                    checker.check(path, kind)
            check_written_scenes(args.tool, checker, s, work)
            check_agreement(args.tool, checker, root, work)

    for line in checker.failures:
        print(line)
    print(f"{checker.checked} files validated, {len(checker.failures)} problems")
    return 1 if checker.failures else 0


if __name__ == "__main__":
    sys.exit(main())
