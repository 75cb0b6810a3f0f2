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
