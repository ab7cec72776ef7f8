# SPDX-FileCopyrightText: 2026 Simplex Dual developers
#
# SPDX-License-Identifier: GPL-3.0-or-later

"""What the operators share: the options every conversion takes, defined once (the
operators' redo panel and the sidebar's settings, :mod:`..ui.properties`, use these
definitions and names), the poll of the operators that work on the active mesh, and
:class:`JobOperator`, the progress and cancellation of operators that take seconds."""

import threading

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

from ..core import CENTER_OF_MASS, DEFAULT_W, METHODS, TANGENT_PLANES, MeshError

METHOD_TEXT = {  # core method -> (label, tooltip)
    TANGENT_PLANES: ("Tangent Planes",
                     "Place each new vertex where the surface's tangent planes around it meet, "
                     "so the shape keeps its size (Galdames & Jaillet 2010)"),
    CENTER_OF_MASS: ("Center of Mass",
                     "Place each new vertex at the center of its face, like Blender's Dual Mesh node: "
                     "fast, but the shape shrinks"),
}
METHOD_ITEMS = [(method.upper(), *METHOD_TEXT[method]) for method in METHODS]  # Blender enums in capitals
CORE_METHOD = {method.upper(): method for method in METHODS}


class MethodOptions:
    """Annotations of where the new vertices go: method and smoothness (operators, modifiers, settings)."""

    method: EnumProperty(name="Method", items=METHOD_ITEMS, default=TANGENT_PLANES.upper(),
                         description="Where the vertices of the converted mesh are placed")
    # w is the weight of eq. (15) of the paper: 0 leaves each vertex at its face's center.
    w: FloatProperty(
        name="Smoothness", default=DEFAULT_W, min=0.0, soft_max=1.0, precision=4,
        description="How far each new vertex moves from its face's center toward the tangent planes "
                    "of the surface: 0 keeps it at the center (the shape shrinks), "
                    "the default 1/6 keeps a sphere exactly round")


class ConversionOptions(MethodOptions):
    """Annotations of the conversion options (a mixin for operators and property groups)."""

    refine: IntProperty(
        name="Refine", default=0, min=0, soft_max=10,
        description="Extra passes that make the conversion undo itself: the result is the mesh whose own "
                    "conversion gives back what you started from. 0 is the single pass of the paper; "
                    "each pass costs about one more conversion")
    keep_original: BoolProperty(name="Keep Original", default=True,
                                description="Add the result as a new object instead of replacing the source")
    use_evaluated: BoolProperty(name="Apply Modifiers", default=True,
                                description="Convert the mesh as it looks with its modifiers applied")


CONVERSION_OPTION_NAMES = (*MethodOptions.__annotations__, *ConversionOptions.__annotations__)


def draw_convert_options(layout, owner):
    """The conversion options of an operator or of the panel's settings (same names)."""
    layout.use_property_split = True
    layout.prop(owner, "method")
    row = layout.row()
    row.enabled = owner.method == TANGENT_PLANES.upper()
    row.prop(owner, "w")
    layout.prop(owner, "refine")
    layout.prop(owner, "keep_original")
    layout.prop(owner, "use_evaluated")


def refuse(cls, message):
    """``poll`` helper: say why the operator is grayed out (its tooltip shows ``message``); False."""
    cls.poll_message_set(message)
    return False


class ActiveMeshOperator:
    """Operator mixin: runs on the active mesh object, in one of the context modes ``modes``."""

    modes = ("OBJECT",)
    MODE_HINTS = {("OBJECT",): "Switch to Object Mode first",
                  ("OBJECT", "EDIT_MESH"): "Switch to Object Mode or mesh Edit Mode first"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None:
            return refuse(cls, "No active object: click a mesh object first")
        if obj.type != "MESH":
            return refuse(cls, f"The active object, {obj.name}, is not a mesh")
        if context.mode not in cls.modes:
            return refuse(cls, cls.MODE_HINTS[cls.modes])
        return True


class ActiveMeshInObjectMode(ActiveMeshOperator):
    """Operator mixin: runs on the active mesh object, in Object Mode."""


class ActiveMeshInObjectOrEditMode(ActiveMeshOperator):
    """Operator mixin: runs on the active mesh object, in Object Mode or in its Edit Mode."""

    modes = ("OBJECT", "EDIT_MESH")


# Callables (event, fraction, text), event "begin", "update" or "end", told of every
# progress report of a JobOperator. Empty in use; tests listen here, since Blender's
# progress indicator cannot be read back from Python.
progress_observers = []


class Progress:
    """One operator run's progress: Blender's progress indicator and the status bar text.

    Main thread only (it calls Blender).
    """

    def __init__(self, context, title, cancelable):
        self.window_manager = context.window_manager
        self.workspace = getattr(context, "workspace", None)  # None without a window
        self.title = title
        self.hint = " · Esc to cancel" if cancelable else ""
        self.running = True
        self.window_manager.progress_begin(0.0, 1.0)
        self._tell("begin", 0.0, title)

    def update(self, fraction, text):
        fraction = min(max(fraction, 0.0), 1.0)  # 0.1 + 0.9 * 1 is 1.0000000000000002
        self.window_manager.progress_update(fraction)
        if self.workspace is not None:
            self.workspace.status_text_set(f"{self.title}: {text} ({100 * fraction:.0f} %){self.hint}")
        self._tell("update", fraction, text)

    def end(self):
        if not self.running:
            return
        self.running = False
        self.window_manager.progress_end()
        if self.workspace is not None:
            self.workspace.status_text_set(None)
        self._tell("end", 1.0, self.title)

    @staticmethod
    def _tell(event, fraction, text):
        for observer in progress_observers:
            observer(event, fraction, text)


class JobCanceledError(Exception):
    """Raised inside a job's work by its ``report`` once the job was canceled."""


class Job:
    """Work on arrays that may take seconds, with progress and cancellation.

    ``work(report)`` computes from arrays only, never Blender data (it may run in a worker
    thread), calls ``report(fraction in [0, 1], text)`` between pieces of work and returns
    the result. ``report`` raises :class:`JobCanceledError` once :meth:`cancel` was called.
    :meth:`run` runs the work here; :meth:`start` runs it in a daemon thread, whose
    :attr:`fraction` and :attr:`text` the main thread reads until :attr:`done`.
    """

    def __init__(self, work, on_progress=None):
        self.work, self.on_progress = work, on_progress
        self.fraction, self.text = 0.0, ""
        self.result, self.error = None, None
        self._cancel = threading.Event()
        self._thread = None

    def report(self, fraction, text):
        if self._cancel.is_set():
            raise JobCanceledError
        self.fraction, self.text = fraction, text
        if self.on_progress is not None:
            self.on_progress(fraction, text)

    def run(self):
        return self.work(self.report)

    def start(self):
        self._thread = threading.Thread(target=self._main, name="simplex_dual job", daemon=True)
        self._thread.start()

    def _main(self):
        try:
            self.result = self.work(self.report)
        except BaseException as error:  # handed to the main thread by outcome()
            self.error = error

    @property
    def done(self):
        return self._thread is not None and not self._thread.is_alive()

    @property
    def canceled(self):
        return self._cancel.is_set()

    def cancel(self):
        self._cancel.set()

    def wait(self, timeout=None):
        self._thread.join(timeout)

    def outcome(self):
        """The result of the finished work; raises what the work raised."""
        if self.error is not None:
            raise self.error
        return self.result


TIMER_INTERVAL = 0.1  # s between progress redraws of a running JobOperator
NAVIGATION_EVENTS = {"MIDDLEMOUSE", "WHEELUPMOUSE", "WHEELDOWNMOUSE", "TRACKPADPAN", "TRACKPADZOOM",
                     "MOUSEMOVE", "INBETWEEN_MOUSEMOVE"}


class JobOperator:
    """Operator mixin for work that may take seconds (a round trip and its distances).

    A subclass defines ``prepare(context)``: reads what it needs from Blender (main thread)
    and returns the ``work`` of a :class:`Job`, or None after reporting why not; and
    ``finish(context, result)``: writes the result to Blender data, returns {"FINISHED"}.
    ``execute`` (scripts, background mode) runs the work at once; ``invoke`` (buttons,
    menus) runs it in a worker thread while a modal loop shows its progress, lets the
    view be navigated, and cancels on Esc, leaving everything as it was. Both report
    progress (:class:`Progress`). A MeshError becomes one ERROR report about ``self.subject``.
    """

    subject = ""

    def execute(self, context):
        work = self.prepare(context)
        if work is None:
            return {"CANCELLED"}
        progress = Progress(context, self.bl_label, cancelable=False)
        try:
            result = Job(work, on_progress=progress.update).run()
        except MeshError as error:
            self.report({"ERROR"}, f"{self.subject}: {error}.")
            return {"CANCELLED"}
        finally:
            progress.end()
        return self.finish(context, result)

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:  # no event loop to drive a modal operator
            return self.execute(context)
        work = self.prepare(context)
        if work is None:
            return {"CANCELLED"}
        self._progress = Progress(context, self.bl_label, cancelable=True)
        self._job = Job(work)
        self._job.start()
        window_manager = context.window_manager
        self._timer = window_manager.event_timer_add(TIMER_INTERVAL, window=context.window)
        window_manager.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        job = self._job
        if event.type == "ESC" and not job.canceled:
            job.cancel()  # the work stops at its next report
            self._progress.update(job.fraction, "canceling")
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"} if event.type in NAVIGATION_EVENTS else {"RUNNING_MODAL"}
        if not job.done:
            if not job.canceled:
                self._progress.update(job.fraction, job.text)
            return {"RUNNING_MODAL"}
        self._stop(context)
        try:
            result = job.outcome()
            if job.canceled:  # Esc came as the work ended: keep the promise that nothing changes
                raise JobCanceledError
        except JobCanceledError:
            self.report({"INFO"}, f"{self.bl_label} canceled: nothing was changed")
            return {"CANCELLED"}
        except MeshError as error:
            self.report({"ERROR"}, f"{self.subject}: {error}.")
            return {"CANCELLED"}
        return self.finish(context, result)

    def cancel(self, context):
        """Blender ends the operator (the window closes, a file is loaded): stop the work first."""
        self._job.cancel()
        self._job.wait()
        self._stop(context)

    def _stop(self, context):
        if self._timer is not None:
            context.window_manager.event_timer_remove(self._timer)
            self._timer = None
        self._progress.end()
