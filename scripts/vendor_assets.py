"""Vendor the book's JavaScript (MathJax, RequireJS, the widget manager) from npm.

The built book must work with no network: equations are typeset by a local
MathJax and the saved widget states are rendered by a local copy of the
Jupyter widget manager, loaded with a local RequireJS. This script takes them
from pinned npm registry packages (``npm pack``), checks each tarball against
its registry integrity hash, and unpacks the files the book needs into
``<book>/_assets/vendor`` (a generated folder, listed in ``html_static_path``).
Tarballs are cached in ``_build/npm-cache``, so a rebuild downloads nothing.

Usage::

    python scripts/vendor_assets.py [BOOK_SOURCE_DIR]   # default: book/
"""

import base64
import dataclasses
import hashlib
import json
import shutil
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CACHE = ROOT / "_build" / "npm-cache"


@dataclasses.dataclass(frozen=True)
class Package:
    """One npm package and the parts of it the book serves.

    ``files`` maps a path inside the tarball (a file, a folder, or a glob of files)
    to a path under ``vendor/`` (for a glob, the folder the files go to).
    """

    name: str
    version: str
    integrity: str  # the registry's ``dist.integrity``
    files: dict
    exclude: tuple = ()  # file-name patterns left out of copied folders

    @property
    def tarball_name(self):
        return f"{self.name.lstrip('@').replace('/', '-')}-{self.version}.tgz"


FONTS = ("woff2",)
"""The widget manager's font formats the site serves: woff2, which every current browser
reads (the browser tests record each request; older formats are asked for only when it
is missing)."""

# The TeX extensions MathJax autoloads for the macros the pages use (measured: the book's
# pages ask for boldsymbol only). A page that needs another one asks for a file the site
# does not have, and the browser tests fail naming it: add its name here.
MATHJAX_EXTENSIONS = ("boldsymbol",)

PACKAGES = (
    Package(
        "mathjax",
        "3.2.2",
        "sha512-Bt+SSVU8eBG27zChVewOicYs7Xsdt40qm4+UpHyX7k0/O9NliPc+x77k1/FEsPsjKPZGJvtRZM1vO+geW0OhGw==",
        {
            # the combined component the pages load (it holds the menu, ui/menu), the
            # TeX extensions the book's pages autoload (MATHJAX_EXTENSIONS), its fonts
            # (woff, which every browser reads), and the accessibility modules the menu
            # loads when a reader turns them on; not the other combined components, the
            # other extensions and font formats, or the user-interface modules the
            # combined component holds
            "package/es5/tex-mml-chtml.js": "mathjax/tex-mml-chtml.js",
            **{
                f"package/es5/input/tex/extensions/{name}.js": (
                    f"mathjax/input/tex/extensions/{name}.js"
                )
                for name in MATHJAX_EXTENSIONS
            },
            "package/es5/output/chtml/fonts/woff-v2": "mathjax/output/chtml/fonts/woff-v2",
            "package/es5/a11y": "mathjax/a11y",
            "package/LICENSE": "mathjax/LICENSE",
        },
    ),
    Package(
        "requirejs",
        "2.3.8",
        "sha512-7/cTSLOdYkNBNJcDMWf+luFvMriVm7eYxp4BcFCsAX0wF421Vyce5SXP17c+Jd5otXKGNehIonFlyQXSowL6Mw==",
        {"package/require.js": "requirejs/require.js"},
    ),
    Package(
        "@jupyter-widgets/html-manager",
        "1.0.15",
        "sha512-5thBIV6ymNgmPVOHvzx+gGy8ZSKmSazhtGw4/c4xJDVzRhG9PTeQsRjF3FUTopvFi//SABeNz1yp47bCrJ3CQA==",
        {
            "package/dist": "npm/@jupyter-widgets/html-manager/dist",
            # the widget modules' own public path (see book/_js/widgets-config.js)
            **{f"package/dist/*.{ext}": "npm/@jupyter-widgets" for ext in FONTS},
        },
        # woff2 is the font format every current browser reads (FONTS): not the woff, svg,
        # ttf and eot copies; the pages ask for the fonts both in dist/ (the manager's
        # style sheet) and at the modules' public path, so both hold them
        exclude=(
            "*.map",
            "embed.js",
            "embed.js.LICENSE.txt",
            "libembed-amd.js",
            "*.svg",
            "*.ttf",
            "*.eot",
            "*.woff",
        ),
    ),
)

# What the book's configuration (_config.yml) points at, relative to _static/.
MATHJAX = "vendor/mathjax/tex-mml-chtml.js"
REQUIREJS = "vendor/requirejs/require.js"
WIDGET_MANAGER = "vendor/npm/@jupyter-widgets/html-manager/dist/embed-amd.js"


def _integrity(path):
    digest = hashlib.sha512(Path(path).read_bytes()).digest()
    return "sha512-" + base64.b64encode(digest).decode()


def fetch(package, cache=CACHE):
    """The package's tarball from the npm registry (cached), integrity checked.

    Raises
    ------
    RuntimeError
        When npm fails or the tarball does not match the pinned integrity.
    """
    cache = Path(cache)
    cache.mkdir(parents=True, exist_ok=True)
    tarball = cache / package.tarball_name
    if not tarball.exists() or _integrity(tarball) != package.integrity:
        with tempfile.TemporaryDirectory(dir=cache) as scratch:
            command = ["npm", "pack", f"{package.name}@{package.version}", "--loglevel=error"]
            try:
                result = subprocess.run(
                    command + ["--pack-destination", scratch],
                    capture_output=True,
                    text=True,
                )
            except FileNotFoundError:
                raise RuntimeError(
                    "npm is needed to vendor the book's JavaScript (apt-get install npm)"
                ) from None
            if result.returncode != 0:
                raise RuntimeError(
                    f"npm pack {package.name}@{package.version} failed: {result.stderr.strip()} "
                    "(the npm registry must be reachable once; the tarball is then cached in "
                    f"{cache})"
                )
            Path(scratch, package.tarball_name).replace(tarball)
    found = _integrity(tarball)
    if found != package.integrity:
        tarball.unlink()
        raise RuntimeError(
            f"{package.name}@{package.version}: integrity {found} does not match the pin "
            f"{package.integrity}"
        )
    return tarball


def _stamp(packages):
    return {
        p.name: {
            "version": p.version,
            "integrity": p.integrity,
            "files": p.files,
            "exclude": list(p.exclude),
        }
        for p in packages
    }


def vendor(source_dir, packages=PACKAGES, cache=CACHE):
    """Unpack the pinned packages into ``<source_dir>/_assets/vendor``.

    Does nothing when the folder already holds exactly these versions. Returns the
    vendor folder.
    """
    target = Path(source_dir) / "_assets" / "vendor"
    stamp_file = target / "vendored.json"
    if stamp_file.exists() and json.loads(stamp_file.read_text()) == _stamp(packages):
        return target
    staging = Path(tempfile.mkdtemp(prefix=".vendor-", dir=Path(source_dir)))
    try:
        for package in packages:
            with tarfile.open(fetch(package, cache)) as archive:
                archive.extractall(staging / "unpacked" / package.tarball_name, filter="data")
            unpacked = staging / "unpacked" / package.tarball_name
            for inside, outside in package.files.items():
                origin, destination = unpacked / inside, staging / "vendor" / outside
                destination.parent.mkdir(parents=True, exist_ok=True)
                if "*" in inside:
                    destination.mkdir(exist_ok=True)
                    for match in sorted(unpacked.glob(inside)):
                        shutil.copy2(match, destination / match.name)
                elif origin.is_dir():
                    ignore = shutil.ignore_patterns(*package.exclude)
                    shutil.copytree(origin, destination, ignore=ignore)
                else:
                    shutil.copy2(origin, destination)
        (staging / "vendor" / "vendored.json").write_text(
            json.dumps(_stamp(packages), indent=1) + "\n"
        )
        if target.exists():
            shutil.rmtree(target)
        target.parent.mkdir(parents=True, exist_ok=True)
        (staging / "vendor").rename(target)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return target


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    source_dir = Path(argv[0]) if argv else ROOT / "book"
    try:
        target = vendor(source_dir)
    except RuntimeError as error:
        print(f"vendor_assets: {error}", file=sys.stderr)
        return 1
    print(f"vendored into {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
