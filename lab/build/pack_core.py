"""Pack the mmlab package into a deterministic zip for the in-browser worker.

    python lab/build/pack_core.py py_core/mmlab build/py/mmlab.zip

The worker puts the zip on sys.path (zipimport), so only .py files are packed,
in sorted order with a fixed timestamp: the same sources give the same bytes,
and the page's cache-busting hash changes only when the code does.
"""
import pathlib
import sys
import zipfile


def pack(package_dir, out_file):
    package_dir = pathlib.Path(package_dir).resolve()
    root = package_dir.parent
    files = sorted(p for p in package_dir.rglob("*.py") if "__pycache__" not in p.parts)
    with zipfile.ZipFile(str(out_file), "w", zipfile.ZIP_DEFLATED) as archive:
        for path in files:
            info = zipfile.ZipInfo(path.relative_to(root).as_posix(), date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, path.read_bytes())
    return len(files)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: pack_core.py PACKAGE_DIR OUT.zip")
    pack(sys.argv[1], sys.argv[2])
