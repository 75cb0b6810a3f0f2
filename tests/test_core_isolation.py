"""swqa_core is ROS-free: it imports with rclpy unimportable, and installs with plain pip."""

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CORE = ROOT / "src" / "swqa_core"

BLOCK = """
import importlib.abc, sys
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name.split('.')[0] in ('rclpy', 'rosidl_runtime_py', 'swqa_msgs', 'rosgraph_msgs'):
            raise ImportError('blocked: ' + name)
sys.meta_path.insert(0, Block())
import pkgutil, importlib, swqa_core
for m in pkgutil.walk_packages(swqa_core.__path__, 'swqa_core.'):
    importlib.import_module(m.name)
print('imported', swqa_core.__file__)
"""


def test_imports_without_rclpy():
    out = subprocess.run([sys.executable, "-c", BLOCK], cwd=CORE, capture_output=True,
                         text=True, check=True)
    assert "imported" in out.stdout and str(CORE) in out.stdout


def test_no_ros_import_in_source():
    for path in (CORE / "swqa_core").rglob("*.py"):
        text = path.read_text()
        assert "import rclpy" not in text and "from rclpy" not in text, path


def test_plain_pip_install(tmp_path):
    source = tmp_path / "src"      # a copy: pip builds in the tree it is given
    shutil.copytree(CORE, source, ignore=shutil.ignore_patterns("build", "*.egg-info"))
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                    "--no-build-isolation", "--target", str(target), str(source)],
                   check=True, capture_output=True, cwd=tmp_path)
    code = BLOCK.replace("import pkgutil", f"sys.path.insert(0, {str(target)!r})\nimport pkgutil")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=tmp_path,
                         env={"PATH": "/usr/bin:/bin", "SWQA_CONFIG_DIR": str(ROOT / "config")})
    assert str(target) in out.stdout


# -- the layers of the core, and of the tree ----------------------------------------------
# swqa_core's rooms from the bottom up (docs/design.md): a module may import its own room
# and any room of a lower layer, never one of its own layer or above.
CORE_LAYERS = (
    ("errors", "version", "paper_values", "batch", "jit"),
    ("schema",),
    ("model", "criteria"),
    ("design",),
    ("control",),
    ("sim",),
    ("scenario",),
    ("analysis",),
    ("campaign", "cli"),
    ("tuning", "reports"),
)


def _imports(path, package):
    """The dotted modules a source file imports (relative imports resolved)."""
    import ast
    tree = ast.parse(path.read_text(), str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            found += [module] + [f"{module}.{a.name}" for a in node.names]
    return found


def _core_modules():
    root = CORE / "swqa_core"
    for path in sorted(root.rglob("*.py")):
        parts = path.relative_to(root.parent).with_suffix("").parts
        package = ".".join(parts if path.name == "__init__.py" else parts[:-1])
        yield path, ".".join(p for p in parts if p != "__init__"), package


def test_the_cores_imports_never_run_back_up_a_layer():
    layer = {room: i for i, rooms in enumerate(CORE_LAYERS) for room in rooms}
    rooms = {p.stem if p.is_file() else p.name for p in (CORE / "swqa_core").iterdir()
             if p.name != "__pycache__" and not p.name.startswith("__init__")}
    assert rooms == set(layer), f"rooms without a layer: {rooms ^ set(layer)}"
    upward = []
    for path, module, package in _core_modules():
        own = module.split(".")[1] if "." in module else None
        if own is None:
            continue
        for target in _imports(path, package):
            parts = target.split(".")
            if parts[0] != "swqa_core" or len(parts) < 2 or parts[1] not in layer:
                continue
            if parts[1] != own and layer[parts[1]] >= layer[own]:
                upward.append(f"{module} -> {target}")
    assert not upward, "imports that run back up a layer: " + ", ".join(sorted(set(upward)))


def test_the_trees_packages_import_each_other_without_a_cycle():
    packages = [p.name for p in (ROOT / "src").iterdir() if (p / p.name).is_dir()]
    uses = {name: set() for name in packages}
    for name in packages:
        for path in (ROOT / "src" / name / name).rglob("*.py"):
            for target in _imports(path, name):
                top = target.split(".")[0]
                if top in uses and top != name:
                    uses[name].add(top)
    assert not uses["swqa_core"], f"swqa_core imports {uses['swqa_core']}"
    state = {}

    def visit(name, trail):
        if state.get(name) == "open":
            raise AssertionError("a cycle of packages: " + " -> ".join(trail + [name]))
        if state.get(name) is None:
            state[name] = "open"
            for other in sorted(uses[name]):
                visit(other, trail + [name])
            state[name] = "done"

    for name in sorted(uses):
        visit(name, [])
