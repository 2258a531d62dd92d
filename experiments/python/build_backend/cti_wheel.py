"""cti's PEP 517 build backend: `pip install .` and `python -m build --wheel` without a package index.

The wheel holds the package cti (its .py files, the compiled module _cti, type stubs) and the
`cti` program (cti/bin/cti, run by the `cti` command that pip puts on PATH). Both are built by
CMake for the interpreter that runs this backend, with the cti libraries linked in statically,
so the wheel needs only the system libraries scripts/setup.sh installs. The build folder is
build/wheel-<interpreter tag> in the source tree (kept, so a second build is incremental);
`--config-settings build-dir=DIR` puts it elsewhere, `cmake.define.NAME=VALUE` adds a CMake
option, and `jobs=N` caps the parallel compiles (CMAKE_BUILD_PARALLEL_LEVEL otherwise).

No sdist: cti is installed from a clone of its repository.
"""
from __future__ import annotations

import base64
import hashlib
import os
import re
import shutil
import stat
import subprocess
import sys
import sysconfig
import tempfile
import zipfile
from pathlib import Path

SOURCE_DIR = Path(__file__).resolve().parents[3]
PACKAGE_DIR = SOURCE_DIR / "experiments" / "python" / "cti"


# ---- pyproject.toml: tomllib on Python >= 3.11, tomli where installed, else the subset cti uses

def _read_pyproject() -> dict:
    text = (SOURCE_DIR / "pyproject.toml").read_text(encoding="utf-8")
    try:
        import tomllib  # Python >= 3.11
    except ImportError:
        try:
            import tomli as tomllib
        except ImportError:
            return _parse_simple_toml(text)
    return tomllib.loads(text)


def _parse_simple_toml(text: str) -> dict:
    """Tables, and keys whose values are strings, lists of strings or one-line inline tables of
    strings: all that pyproject.toml holds."""
    import ast

    root: dict = {}
    table = root
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()  # no value in pyproject.toml holds a '#'
        if not line:
            continue
        if line.startswith("["):
            table = root
            for part in line.strip("[]").split("."):
                table = table.setdefault(part.strip(), {})
            continue
        key, value = (s.strip() for s in line.split("=", 1))
        if value.startswith("{"):
            inner = {}
            for item in re.findall(r'([\w.-]+)\s*=\s*("[^"]*")', value):
                inner[item[0]] = ast.literal_eval(item[1])
            table[key] = inner
        else:
            table[key] = ast.literal_eval(value)
    return root


def _version() -> str:
    cmake = (SOURCE_DIR / "CMakeLists.txt").read_text(encoding="utf-8")
    m = re.search(r"project\(cti\s+VERSION\s+([0-9.]+)", cmake)
    if not m:
        raise RuntimeError("cti_wheel: no project(cti VERSION ...) in CMakeLists.txt")
    return m.group(1)


# ---- wheel names and metadata

def _tag() -> str:
    """The wheel's tag for this interpreter: the module is built for its ABI and platform."""
    impl = {"cpython": "cp", "pypy": "pp"}.get(sys.implementation.name, sys.implementation.name)
    version = f"{sys.version_info.major}{sys.version_info.minor}"
    abi = f"{impl}{version}{getattr(sys, 'abiflags', '')}"
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{impl}{version}-{abi}-{platform}"


def _metadata(project: dict, version: str) -> str:
    lines = ["Metadata-Version: 2.1", f"Name: {project['name']}", f"Version: {version}",
             f"Summary: {project.get('description', '')}", f"Requires-Python: {project.get('requires-python', '')}"]
    lines += [f"Requires-Dist: {d}" for d in project.get("dependencies", [])]
    for extra, deps in project.get("optional-dependencies", {}).items():
        lines.append(f"Provides-Extra: {extra}")
        lines += [f'Requires-Dist: {d}; extra == "{extra}"' for d in deps]
    readme = SOURCE_DIR / project.get("readme", "README.md")
    body = readme.read_text(encoding="utf-8") if readme.is_file() else ""
    lines.append("Description-Content-Type: text/markdown")
    return "\n".join(lines) + "\n\n" + body


def _entry_points(project: dict) -> str:
    scripts = project.get("scripts", {})
    return "[console_scripts]\n" + "".join(f"{name} = {target}\n" for name, target in scripts.items())


def _dist_info_files(project: dict, version: str, tag: str) -> dict[str, bytes]:
    wheel = f"Wheel-Version: 1.0\nGenerator: cti_wheel {version}\nRoot-Is-Purelib: false\nTag: {tag}\n"
    files = {
        "METADATA": _metadata(project, version),
        "WHEEL": wheel,
        "entry_points.txt": _entry_points(project),
        "top_level.txt": "cti\n",
    }
    license_file = SOURCE_DIR / "LICENSE"
    if license_file.is_file():
        files["LICENSE"] = license_file.read_text(encoding="utf-8")
    return {k: v.encode("utf-8") for k, v in files.items()}


def _dist_info_name(project: dict, version: str) -> str:
    return f"{project['name']}-{version}.dist-info"


# ---- the CMake build

def _setting(config_settings, name, default=None):
    value = (config_settings or {}).get(name, default)
    return value[-1] if isinstance(value, list) else value


def _cmake_build(config_settings) -> Path:
    """Configures and builds the module and the program; returns the build folder."""
    if shutil.which("cmake") is None:
        raise RuntimeError("cti_wheel: cmake is not on PATH (Debian: bash scripts/setup.sh installs it)")
    tag = _tag()
    build_dir = Path(_setting(config_settings, "build-dir", SOURCE_DIR / "build" / f"wheel-{tag}")).resolve()
    defines = dict(_read_pyproject().get("tool", {}).get("cti-wheel", {}).get("cmake-defines", {}))
    for key, value in (config_settings or {}).items():
        if key.startswith("cmake.define."):
            defines[key[len("cmake.define."):]] = value[-1] if isinstance(value, list) else value
    defines.setdefault("CMAKE_BUILD_TYPE", "Release")
    defines["Python_EXECUTABLE"] = sys.executable
    configure = ["cmake", "-S", str(SOURCE_DIR), "-B", str(build_dir)]
    if shutil.which("ninja") and not (build_dir / "CMakeCache.txt").is_file():
        configure += ["-G", "Ninja"]
    configure += [f"-D{k}={v}" for k, v in sorted(defines.items())]
    _run(configure)
    build = ["cmake", "--build", str(build_dir), "--target", "cti_python", "cti"]
    jobs = _setting(config_settings, "jobs", os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1))
    build += ["--parallel", str(jobs)]
    _run(build)
    return build_dir


def _run(command: list[str]) -> None:
    print("cti_wheel:", " ".join(command), file=sys.stderr, flush=True)
    # The build's output goes to stderr: pip shows it with -v, and on failure.
    r = subprocess.run(command, stdout=sys.stderr, stderr=sys.stderr)
    if r.returncode != 0:
        raise RuntimeError(f"cti_wheel: `{' '.join(command)}` failed with exit {r.returncode}")


def _package_files(build_dir: Path) -> dict[str, Path]:
    """Wheel path -> file: the package's sources, stubs and data (the palette), the module, the program."""
    files: dict[str, Path] = {}
    for p in sorted(PACKAGE_DIR.rglob("*")):
        if p.is_file() and "__pycache__" not in p.parts and p.suffix in (".py", ".pyi", ".typed", ".json"):
            files["cti/" + p.relative_to(PACKAGE_DIR).as_posix()] = p
    modules = sorted((build_dir / "experiments" / "python" / "cti").glob("_cti*.so"))
    program = build_dir / "experiments" / "cti"
    if len(modules) != 1 or not program.is_file():
        raise RuntimeError(f"cti_wheel: the build in {build_dir} made no single _cti module and cti program")
    files["cti/" + modules[0].name] = modules[0]
    files["cti/bin/cti"] = program
    return files


def _entry(arcname: str) -> zipfile.ZipInfo:
    # A fixed date: the same sources give the same wheel.
    zi = zipfile.ZipInfo(arcname, date_time=(2026, 1, 1, 0, 0, 0))
    zi.external_attr = (stat.S_IFREG | 0o644) << 16
    zi.compress_type = zipfile.ZIP_DEFLATED
    return zi


def _record_line(path: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{path},sha256={digest},{len(data)}"


def _write_wheel(wheel_directory: str, files: dict[str, Path], dist_info: dict[str, bytes], project: dict,
                 version: str, tag: str) -> str:
    name = f"{project['name']}-{version}-{tag}.whl"
    info = _dist_info_name(project, version)
    target = Path(wheel_directory) / name
    records = []
    fd, tmp = tempfile.mkstemp(dir=wheel_directory, prefix=".cti-wheel-", suffix=".tmp")
    os.close(fd)
    try:
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as z:
            for arcname, path in files.items():
                data = path.read_bytes()
                zi = _entry(arcname)
                executable = os.access(path, os.X_OK) and not arcname.endswith((".py", ".pyi"))
                # Regular-file bits too: pip keeps the executable bit only on a regular file's mode.
                zi.external_attr = (stat.S_IFREG | (0o755 if executable else 0o644)) << 16
                z.writestr(zi, data)
                records.append(_record_line(arcname, data))
            for fname, data in dist_info.items():
                arcname = f"{info}/{fname}"
                z.writestr(_entry(arcname), data)
                records.append(_record_line(arcname, data))
            records.append(f"{info}/RECORD,,")
            z.writestr(_entry(f"{info}/RECORD"), "\n".join(records) + "\n")
        os.replace(tmp, target)  # a half-written wheel is never left under its name
    except BaseException:
        os.unlink(tmp)
        raise
    return name


# ---- the PEP 517 hooks

def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    project, version = _read_pyproject()["project"], _version()
    info = Path(metadata_directory) / _dist_info_name(project, version)
    info.mkdir(parents=True, exist_ok=True)
    for fname, data in _dist_info_files(project, version, _tag()).items():
        (info / fname).write_bytes(data)
    return info.name


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    project, version, tag = _read_pyproject()["project"], _version(), _tag()
    build_dir = _cmake_build(config_settings)
    return _write_wheel(wheel_directory, _package_files(build_dir), _dist_info_files(project, version, tag), project,
                        version, tag)
