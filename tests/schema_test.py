#!/usr/bin/env python3
"""docs/scene.schema.json against the scenes meshlit ships and against scenes it must refuse.

Usage: schema_test.py SCHEMA SCENES_DIR

Checks, with the jsonschema module (Debian's python3-jsonschema):
  - the schema is a valid JSON Schema of the draft it names;
  - every SCENES_DIR/*.json validates (and has no key given twice, which meshlit refuses);
  - every ```json block of scene-format.md beside the schema (the user guide's examples) validates;
  - every `default` and `examples` value in the schema, put into a scene at its place, validates;
  - hand-written bad scenes (unknown keys at several depths, size 0, 9 lights, ...) are rejected.
Prints one line per failure and exits 1 if there is any.
"""

import glob
import json
import os
import re
import sys

import jsonschema

failures = []


def fail(message):
    failures.append(message)
    print("FAIL: " + message)


def no_duplicates(pairs):
    keys = [k for k, _ in pairs]
    for k in keys:
        if keys.count(k) > 1:
            raise ValueError("key %r given twice" % k)
    return dict(pairs)


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f, object_pairs_hook=no_duplicates)


def errors(validator, scene):
    return sorted(validator.iter_errors(scene), key=lambda e: list(e.absolute_path))


def where(error):
    path = ""
    for p in error.absolute_path:
        path += "[%d]" % p if isinstance(p, int) else ("." if path else "") + p
    return path or "(top level)"


def resolve(schema, node):
    while "$ref" in node:
        ref = node["$ref"]
        assert ref.startswith("#/"), ref
        target = schema
        for part in ref[2:].split("/"):
            target = target[part]
        merged = dict(target)
        merged.update({k: v for k, v in node.items() if k != "$ref"})
        node = merged
    return node


def places(schema, node, path):
    """Yield (path, property name, property schema) for every property of every object."""
    node = resolve(schema, node)
    branches = node.get("oneOf", []) + [node]
    for branch in branches:
        branch = resolve(schema, branch)
        for name, sub in branch.get("properties", {}).items():
            yield path, name, resolve(schema, sub)
            yield from places(schema, sub, path + [name])
        if isinstance(branch.get("items"), dict):
            yield from places(schema, branch["items"], path + [0])


def scene_with(path, name, value):
    """The smallest scene holding `value` under `name` at `path` (a list of keys and 0s)."""
    inner = {name: value}
    for step in reversed(path):
        inner = [inner] if step == 0 else {step: inner}
    return inner


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    schema_path, scenes_dir = sys.argv[1], sys.argv[2]
    schema = load(schema_path)
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    validator = cls(schema)
    try:
        from importlib.metadata import version
        module_version = version("jsonschema")
    except Exception:  # the version is only for the log
        module_version = "?"
    print("schema %s, %s (jsonschema %s)" % (schema_path, cls.__name__, module_version))

    # The scenes meshlit ships.
    scenes = sorted(glob.glob(os.path.join(scenes_dir, "*.json")))
    if not scenes:
        fail("no scenes in " + scenes_dir)
    for path in scenes:
        try:
            scene = load(path)
        except ValueError as e:
            fail("%s: %s" % (path, e))
            continue
        for e in errors(validator, scene):
            fail("%s:%s: %s" % (path, where(e), e.message))

    # The user guide's examples.
    guide = os.path.join(os.path.dirname(schema_path), "scene-format.md")
    with open(guide, encoding="utf-8") as f:
        blocks = re.findall(r"^```json\n(.*?)^```", f.read(), re.S | re.M)
    if not blocks:
        fail("no ```json examples in " + guide)
    for i, text in enumerate(blocks):
        try:
            scene = json.loads(text, object_pairs_hook=no_duplicates)
        except ValueError as e:
            fail("%s: example %d is not JSON: %s" % (guide, i + 1, e))
            continue
        for e in errors(validator, scene):
            fail("%s: example %d:%s: %s" % (guide, i + 1, where(e), e.message))

    # The schema's own defaults and examples, each in a scene of its own.
    count = 0
    for path, name, sub in places(schema, schema, []):
        values = ([sub["default"]] if "default" in sub else []) + sub.get("examples", [])
        for value in values:
            count += 1
            scene = scene_with(path, name, value)
            for e in errors(validator, scene):
                fail("default or example %s: %s: %s" % (json.dumps(scene), where(e), e.message))
    if count < 30:
        fail("only %d defaults and examples found in the schema" % count)

    # Scenes the schema must refuse, each with the place the error must be found at.
    bad = [
        ("unknown key at top level", {"lite": []}, "(top level)"),
        ("unknown key under camera", {"camera": {"fov": 40}}, "camera"),
        ("unknown key under lights[0].spot", {"lights": [{"spot": {"angle": 3}}]},
         "lights[0].spot"),
        ("unknown key under lights[1]", {"lights": [{}, {"colour": [1, 1, 1, 1]}]}, "lights[1]"),
        ("unknown key under back_material", {"back_material": {"colour": [1, 1, 1, 1]}},
         "back_material"),
        ("size 0", {"size": [0, 600]}, "size[0]"),
        ("size not whole", {"size": [800.5, 600]}, "size[0]"),
        ("9 lights", {"lights": [{}] * 9}, "lights"),
        ("spot cutoff 95", {"lights": [{"spot": {"cutoff": 95}}]}, "lights[0].spot.cutoff"),
        ("material colour over 1", {"material": {"diffuse": [1, 0.8, 1.2, 1]}},
         "material.diffuse[2]"),
        ("light colour negative", {"lights": [{"diffuse": [1, 1, -1, 1]}]},
         "lights[0].diffuse[2]"),
        ("background with alpha", {"background": [0, 0, 0, 1]}, "background"),
        ("unknown shading", {"shading": "smooth"}, "shading"),
        ("unknown view", {"camera": {"view": "above"}}, "camera.view"),
        ("zoom 0", {"camera": {"zoom": 0}}, "camera.zoom"),
        ("view angle 180", {"camera": {"view_angle": 180}}, "camera.view_angle"),
        ("crease angle 181", {"normals": {"crease_angle": 181}}, "normals.crease_angle"),
        ("transform step with two keys",
         {"transform": [{"rotate": [1, 0, 0, 1], "scale": [1, 1, 1]}]}, "transform[0]"),
        ("empty transform step", {"transform": [{}]}, "transform[0]"),
        ("scale factor 0", {"transform": [{"scale": [1, 0, 1]}]}, "transform[0]"),
        ("attenuation all zero", {"lights": [{"attenuation": [0, 0, 0]}]},
         "lights[0].attenuation"),
        ("view_up zero", {"camera": {"view_up": [0, 0, 0]}}, "camera.view_up"),
        ("two_sided a number", {"two_sided": 1}, "two_sided"),
        ("shininess negative", {"material": {"shininess": -2}}, "material.shininess"),
        ("top level an array", [1, 2], "(top level)"),
    ]
    for what, scene, place in bad:
        found = errors(validator, scene)
        if not found:
            fail("accepted (%s): %s" % (what, json.dumps(scene)))
        elif place not in [where(e) for e in found]:
            fail("%s: errors at %s, expected one at %s"
                 % (what, ", ".join(where(e) for e in found), place))

    print("%d scenes, %d guide examples, %d schema defaults and examples, %d bad scenes: %s"
          % (len(scenes), len(blocks), count, len(bad),
             "%d failures" % len(failures) if failures else "all as expected"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
