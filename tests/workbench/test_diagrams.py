"""The page diagrams' store (workbench.diagrams): kept by what they show, the last used kept longest."""

from __future__ import annotations

from workbench import diagrams


def test_the_store_keeps_the_last_used_diagrams():
    store = diagrams._PNGs()
    for k in range(store.SIZE):
        store.put(("kind", str(k)), (b"png", []))
    assert store.get(("kind", "0")) == (b"png", [])               # used: now the newest
    store.put(("kind", "new"), (b"new", []))                      # one too many: the oldest unused goes
    assert ("kind", "1") not in store
    assert ("kind", "0") in store and ("kind", "new") in store
    store.clear()
    assert store.get(("kind", "0")) is None


def test_a_panel_is_known_by_all_it_shows():
    a = diagrams.Panel.of("impulse", "key", [], ((15, 6), (15, 6)), ("1", "2"), "US")
    assert a.ident == diagrams.Panel.of("impulse", "key", ["other results: the key says what they are"],
                                        ((15, 6), (15, 6)), ("1", "2"), "US").ident
    for other in (diagrams.Panel.of("impulse", "key2", [], ((15, 6), (15, 6)), ("1", "2"), "US"),
                  diagrams.Panel.of("impulse", "key", [], ((16, 6), (15, 6)), ("1", "2"), "US"),
                  diagrams.Panel.of("impulse", "key", [], ((15, 6), (15, 6)), ("1", "3"), "US"),
                  diagrams.Panel.of("impulse", "key", [], ((15, 6), (15, 6)), ("1", "2"), "SI"),
                  diagrams.Panel.of("impulse", "key", [], ((15, 6), (15, 6)), ("1", "2"), "US", scale=0.6),
                  diagrams.Panel.of("momentum", "key", [], ((15, 6), (15, 6)), ("1", "2"), "US")):
        assert other.ident != a.ident
