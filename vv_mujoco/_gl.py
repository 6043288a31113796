"""The OpenGL backend MuJoCo renders with, chosen before MuJoCo is imported.

MuJoCo reads ``MUJOCO_GL`` once, when it is first imported. ``import vv_mujoco`` calls :func:`choose_backend`, which
leaves an explicit ``MUJOCO_GL`` and a desktop session (``DISPLAY`` or ``WAYLAND_DISPLAY``) alone and otherwise picks
a headless backend: EGL when its library and a vendor driver are installed, else OSMesa. Nothing here imports MuJoCo.
"""

from __future__ import annotations

import ctypes.util
import os
import sys

__all__ = ["HEADLESS_PACKAGES", "choose_backend", "RenderError"]

HEADLESS_PACKAGES = ("EGL (Debian/Ubuntu: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri) or OSMesa "
                     "(apt-get install libosmesa6)")
"""The system packages that give MuJoCo a headless OpenGL backend."""

_BACKENDS = (("egl", ("EGL",), ("EGL_mesa", "EGL_nvidia")), ("osmesa", ("OSMesa",), ()))


class RenderError(RuntimeError):
    """No OpenGL context could be created for offscreen rendering; the message says what to install or set."""


def _installed(names, any_of) -> bool:
    found = all(ctypes.util.find_library(n) for n in names)
    return found and (not any_of or any(ctypes.util.find_library(n) for n in any_of))


def choose_backend(environ=None) -> str | None:
    """Set ``MUJOCO_GL`` to a headless backend when none is set and there is no display; return the backend.

    Parameters
    ----------
    environ : mutable mapping, optional
        The environment to read and update (default ``os.environ``).

    Returns
    -------
    str or None
        The value of ``MUJOCO_GL`` afterwards (``"egl"``, ``"osmesa"``, a user's own choice), or None when MuJoCo
        is left to its default (a desktop session, another OS, or no headless backend installed).
    """
    environ = os.environ if environ is None else environ
    if environ.get("MUJOCO_GL"):
        return environ["MUJOCO_GL"]
    if not sys.platform.startswith("linux") or environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY"):
        return None
    for backend, libraries, drivers in _BACKENDS:
        if _installed(libraries, drivers):
            environ["MUJOCO_GL"] = backend
            return backend
    return None
