#!/usr/bin/env python3
"""Validate the bundled samples and the files the tool writes against docs/schemas/.

    validate_formats.py --source ROOT [--tool build/apps/superclothoid] [--work DIR]

Every .json under ROOT/samples is validated against the schema of its format (a trajectory
has "frames", a curves file "curves", a sketch "strokes", a scene "rods" or "sketch").
With --tool, `fit`, `simulate` and `animate --no-video` run on small samples into a
temporary folder and the curves.json, trajectory.json and scene.json they write are
validated too (and the written scene is simulated again, as the formats promise). Exit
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
                (("animate", s / "flowers/scene.json", "-o", work / "flowers", "--no-video", "-q",
                  "--duration", "0.1", "--fps", "10"),
                 [(work / "flowers/scene.json", "scene"), (work / "flowers/trajectory.json", "trajectory")]),
                (("animate", s / "sketches/cat.svg", "-o", work / "cat", "--no-video", "-q",
                  "--duration", "0.1", "--fps", "10"),
                 [(work / "cat/scene.json", "scene"), (work / "cat/trajectory.json", "trajectory")]),
                # The scene animate writes is a plain scene: simulate runs it as it is.
                (("simulate", work / "cat/scene.json", "-o", work / "cat.again.trajectory.json",
                  "--duration", "0.05", "-q"),
                 [(work / "cat.again.trajectory.json", "trajectory")]),
            ]
            for command, outputs in jobs:
                try:
                    run(args.tool, *command)
                except RuntimeError as e:
                    checker.failures.append(str(e))
                    continue
                for path, kind in outputs:
                    checker.check(path, kind)

    for line in checker.failures:
        print(line)
    print(f"{checker.checked} files validated, {len(checker.failures)} problems")
    return 1 if checker.failures else 0


if __name__ == "__main__":
    sys.exit(main())
