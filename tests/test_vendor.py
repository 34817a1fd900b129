"""Vendoring the book's JavaScript from npm (scripts/vendor_assets.py)."""

import io
import subprocess
import tarfile
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent


def test_the_configuration_points_at_the_vendored_files(vendor_assets):
    config = yaml.safe_load((ROOT / "_config.yml").read_text())["sphinx"]["config"]
    assert config["mathjax_path"] == vendor_assets.MATHJAX
    scripts = list(config["nb_ipywidgets_js"])
    assert scripts == [vendor_assets.REQUIREJS, "widgets-config.js", vendor_assets.WIDGET_MANAGER]
    assert (ROOT / "book" / "_js" / "widgets-config.js").is_file()
    assert config["html_static_path"] == ["_assets", "_js", "_css"]
    assert config["html_css_files"] == ["book.css"]
    assert (ROOT / "book" / "_css" / "book.css").is_file()
    for path in (vendor_assets.MATHJAX, vendor_assets.REQUIREJS, vendor_assets.WIDGET_MANAGER):
        assert not path.startswith(("http:", "https:", "//"))


def _tarball(files):
    buffer = io.BytesIO()
    with tarfile.open(fileobj=buffer, mode="w:gz") as archive:
        for name, text in files.items():
            data = text.encode()
            info = tarfile.TarInfo(name)
            info.size = len(data)
            archive.addfile(info, io.BytesIO(data))
    return buffer.getvalue()


class FakeNpm:
    """Stands in for ``npm pack``: writes a given tarball, counts the calls."""

    def __init__(self, payload):
        self.payload, self.calls = payload, 0

    def __call__(self, command, **kwargs):
        self.calls += 1
        assert command[:2] == ["npm", "pack"]
        destination = Path(command[command.index("--pack-destination") + 1])
        name, version = command[2].rsplit("@", 1)
        (destination / f"{name}-{version}.tgz").write_bytes(self.payload)
        return subprocess.CompletedProcess(command, 0, "", "")


def test_vendor_unpacks_checks_and_caches(vendor_assets, tmp_path, monkeypatch):
    payload = _tarball(
        {
            "package/dist/a.js": "A",
            "package/dist/a.js.map": "M",
            "package/LICENSE": "L",
            "package/dist/f.woff2": "F",
        }
    )
    cache = tmp_path / "cache"
    cache.mkdir()
    (cache / "probe").write_bytes(payload)
    package = vendor_assets.Package(
        "fake",
        "1.0.0",
        vendor_assets._integrity(cache / "probe"),
        {"package/dist": "fake", "package/dist/*.woff2": "fonts", "package/LICENSE": "fake/L"},
        exclude=("*.map",),
    )
    (tmp_path / "book").mkdir()
    npm = FakeNpm(payload)
    monkeypatch.setattr(vendor_assets.subprocess, "run", npm)
    target = vendor_assets.vendor(tmp_path / "book", packages=(package,), cache=cache)
    assert (target / "fake" / "a.js").read_text() == "A"
    assert not (target / "fake" / "a.js.map").exists()
    assert (target / "fake" / "L").read_text() == "L"
    assert (target / "fonts" / "f.woff2").read_text() == "F"
    assert npm.calls == 1
    vendor_assets.vendor(tmp_path / "book", packages=(package,), cache=cache)
    assert npm.calls == 1  # up to date: nothing fetched again
    (target / "vendored.json").unlink()
    vendor_assets.vendor(tmp_path / "book", packages=(package,), cache=cache)
    assert npm.calls == 1  # re-unpacked from the cached tarball


def test_a_tarball_that_does_not_match_its_pin_is_refused(vendor_assets, tmp_path, monkeypatch):
    package = vendor_assets.Package("fake", "1.0.0", "sha512-AAAA", {"package/x": "x"})
    (tmp_path / "book").mkdir()
    monkeypatch.setattr(vendor_assets.subprocess, "run", FakeNpm(_tarball({"package/x": "x"})))
    with pytest.raises(RuntimeError, match="fake@1.0.0: integrity .* does not match the pin"):
        vendor_assets.vendor(tmp_path / "book", packages=(package,), cache=tmp_path / "cache")
    assert not (tmp_path / "book" / "_assets").exists()
    assert not list((tmp_path / "cache").glob("*.tgz"))  # the bad tarball is not kept


def test_a_failing_npm_is_reported(vendor_assets, tmp_path, monkeypatch):
    def failing(command, **kwargs):
        return subprocess.CompletedProcess(command, 1, "", "npm ERR! 404 Not Found")

    package = vendor_assets.Package("fake", "1.0.0", "sha512-AAAA", {"package/x": "x"})
    (tmp_path / "book").mkdir()
    monkeypatch.setattr(vendor_assets.subprocess, "run", failing)
    with pytest.raises(RuntimeError, match="npm pack fake@1.0.0 failed: npm ERR! 404"):
        vendor_assets.vendor(tmp_path / "book", packages=(package,), cache=tmp_path / "cache")
