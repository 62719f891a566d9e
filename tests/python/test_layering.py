"""The library's layering (docs/design.md): a folder of src/sloshdock includes only the folders above
it, `common -> math -> dynamics -> fdir -> mpc -> tasks -> rl -> eval` (cfd is a side layer on dynamics),
so nothing below eval includes the evaluation library the CLI and the Python module share."""
import os
import re

from conftest import SOURCE_DIR

BELOW_MPC = {"common", "math", "dynamics"}
ALLOWED = {
    "common": {"common"},
    "math": {"common", "math"},
    "dynamics": BELOW_MPC,
    "cfd": BELOW_MPC | {"cfd"},
    "fdir": BELOW_MPC | {"fdir"},
    "mpc": BELOW_MPC | {"fdir", "mpc"},
    "tasks": BELOW_MPC | {"fdir", "mpc", "tasks"},
    "rl": BELOW_MPC | {"fdir", "mpc", "tasks", "rl"},
    "eval": BELOW_MPC | {"fdir", "mpc", "tasks", "rl", "eval"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"sloshdock/([a-z_]+)/', re.MULTILINE)


def test_each_folder_includes_only_the_layers_above_it():
    root = os.path.join(SOURCE_DIR, "src", "sloshdock")
    assert sorted(os.listdir(root)) == sorted(ALLOWED)  # a new folder needs its rule here
    violations, checked = [], 0
    for folder, allowed in ALLOWED.items():
        for directory, _, files in os.walk(os.path.join(root, folder)):
            for name in files:
                if not name.endswith((".h", ".cc")):
                    continue
                with open(os.path.join(directory, name)) as f:
                    included = set(INCLUDE.findall(f.read()))
                checked += 1
                violations += [f"{folder}/{name} includes sloshdock/{x}/" for x in sorted(included - allowed)]
    assert checked > 100
    assert violations == []


# The sub-folders of mpc/ and rl/, each including only itself and those before it
# (docs/design.md, "Layers").
SUB_ALLOWED = {
    "mpc": {"qp": {"qp"}, "attitude": {"qp", "attitude"}, "docking": {"qp", "attitude", "docking"},
            "planar": {"qp", "planar"}},
    "rl": {"nets": {"nets"}, "io": {"nets", "io"}, "buffers": {"nets", "io", "buffers"},
           "algorithms": {"nets", "io", "buffers", "algorithms"}},
}


def test_each_sub_folder_includes_only_the_sub_folders_before_it():
    violations, checked = [], 0
    for folder, rules in SUB_ALLOWED.items():
        root = os.path.join(SOURCE_DIR, "src", "sloshdock", folder)
        sources = [n for n in os.listdir(root) if n.endswith((".h", ".cc"))]
        assert sources == [], f"{folder}/ holds sources outside its sub-folders: {sources}"
        assert sorted(n for n in os.listdir(root) if os.path.isdir(os.path.join(root, n))) == sorted(rules)
        pattern = re.compile(r'^\s*#\s*include\s+"sloshdock/' + folder + r'/([a-z_]+)/', re.MULTILINE)
        for sub, allowed in rules.items():
            for name in os.listdir(os.path.join(root, sub)):
                with open(os.path.join(root, sub, name)) as f:
                    included = set(pattern.findall(f.read()))
                checked += 1
                violations += [f"{folder}/{sub}/{name} includes {folder}/{x}/" for x in sorted(included - allowed)]
    assert checked > 50
    assert violations == []
