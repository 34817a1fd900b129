"""Numba's cache (bva_lib.compiled.numba_cache): stale compiled code goes, wherever it is."""


def test_a_changed_kernel_source_removes_the_cached_code_that_calls_it(tmp_path):
    from types import SimpleNamespace

    from bva_lib.compiled.numba_cache import forget_stale

    source, cache = tmp_path / "kernels.py", tmp_path / "cache"
    source.write_text("x = 1\n")
    cache.mkdir()
    base = "ball_balance._follow-100.py311"  # how Numba names a function's cache files
    dispatcher = SimpleNamespace(
        _cache=SimpleNamespace(_cache_path=str(cache), _impl=SimpleNamespace(filename_base=base))
    )
    compiled = [cache / f"{base}.nbi", cache / f"{base}.1.nbc", cache / f"{base}.2.nbc"]
    other = cache / "ball_balance._newton-50.py311.nbi"  # another function's: kept
    for path in [*compiled, other]:
        path.write_text("")
    assert forget_stale([dispatcher], [source])  # no record yet: removed
    assert not any(p.exists() for p in compiled) and other.exists()
    for path in compiled:
        path.write_text("")
    assert not forget_stale([dispatcher], [source])  # the same source: kept
    assert all(p.exists() for p in compiled)
    source.write_text("x = 2\n")
    assert forget_stale([dispatcher], [source])  # changed: removed
    assert not any(p.exists() for p in compiled) and other.exists()


def test_the_stale_code_is_looked_for_where_numba_keeps_it(tmp_path):
    # with NUMBA_CACHE_DIR (or a read-only package) Numba caches elsewhere: the stamps are
    # written there, for every module whose compiled code calls the kernels
    import subprocess
    import sys

    script = (
        "from bva_lib.compiled import ball_balance, dop853\n"
        "print(ball_balance._follow._cache._cache_path)\n"
        "print(dop853._run._cache._cache_path)\n"
    )
    env = dict(__import__("os").environ, NUMBA_CACHE_DIR=str(tmp_path))
    out = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True
    ).stdout.split()
    assert all(path.startswith(str(tmp_path)) for path in out)
    stamps = {p.name.split("-")[0] for p in tmp_path.rglob("*.kernels.sha256")}
    assert {"ball_balance._follow", "ball_balance._newton", "dop853._run"} <= stamps
