# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""Auto Update: results whose Auto Update is on follow their source's geometry.

A persistent ``depsgraph_update_post`` handler (:func:`note_source_changes`) notices sources
whose geometry changed and puts their auto-updating results in a pending set; one timer
(:func:`run_pending_updates`, :data:`DELAY` seconds later) converts them again through
:func:`..operators.update.update_result`. Throttled: while an update is pending further changes
add nothing, so dragging a vertex of the source converts at most about three times a second,
not on every redraw.

No feedback loop: replacing a result's mesh is a geometry update of the result, and results
are never triggers (an update whose id is a result is ignored, so a result of a result is not
followed either); the handler also does nothing while an update runs (``_updating``), should
the conversion's own depsgraph evaluation report updates. Sources in Edit Mode are skipped:
their mesh data is stale until they leave it, and leaving it is itself a geometry update.
Pending results are kept by ``session_uid`` (never a Python reference, which undo and file
loads invalidate) and looked up when the timer runs.
"""

import bpy
from bpy.app.handlers import persistent

from ..core import MeshError
from ..operators.update import live_source, update_result

DELAY = 0.3  # s from a source's change to the update of its results (and the least time between two)

_pending = set()  # session_uid of results waiting for the timer
_updating = False  # True while run_pending_updates converts (re-entry guard)


def auto_updating_results():
    """Every object whose Auto Update is on and whose source exists."""
    return [obj for obj in bpy.data.objects
            if obj.type == "MESH" and obj.simplex_dual.auto_update and live_source(obj) is not None]


def schedule(result):
    """Update ``result`` after :data:`DELAY` seconds (at most one timer runs for all pending results)."""
    _pending.add(result.session_uid)
    if not bpy.app.timers.is_registered(run_pending_updates):
        bpy.app.timers.register(run_pending_updates, first_interval=DELAY)


@persistent
def note_source_changes(scene, depsgraph):
    """``depsgraph_update_post``: schedule the results of every source whose geometry changed."""
    if _updating:
        return
    changed = {update.id.original.session_uid for update in depsgraph.updates
               if update.is_updated_geometry and isinstance(update.id, bpy.types.Object)}
    if not changed:
        return
    for result in auto_updating_results():
        source = live_source(result)
        if source.session_uid in changed and source.mode != "EDIT" and live_source(source) is None:
            schedule(result)


def run_pending_updates():
    """The timer: convert every pending result again (skipping those no longer live). Returns None (once)."""
    global _updating
    uids = set(_pending)
    _pending.clear()
    results = [obj for obj in bpy.data.objects if obj.session_uid in uids]
    _updating = True
    try:
        depsgraph = bpy.context.evaluated_depsgraph_get()
        for result in results:
            source = live_source(result)
            if not result.simplex_dual.auto_update or source is None or source.mode == "EDIT" \
                    or result.mode == "EDIT":
                continue
            try:
                update_result(result, depsgraph)
            except MeshError as error:  # keep the last good result; the source's problem can be selected
                print(f"Simplex Dual: {result.name} not updated: {source.name}: {error}.")
    finally:
        _updating = False
    return None


def forget_pending():
    _pending.clear()
    if bpy.app.timers.is_registered(run_pending_updates):
        bpy.app.timers.unregister(run_pending_updates)


@persistent
def forget_on_load(*_args):
    """``load_post``: results of the file before are gone."""
    forget_pending()


HANDLERS = (("depsgraph_update_post", note_source_changes), ("load_post", forget_on_load))


def register():
    for name, handler in HANDLERS:
        handlers = getattr(bpy.app.handlers, name)
        if handler not in handlers:
            handlers.append(handler)


def unregister():
    forget_pending()
    for name, handler in HANDLERS:
        handlers = getattr(bpy.app.handlers, name)
        if handler in handlers:
            handlers.remove(handler)
