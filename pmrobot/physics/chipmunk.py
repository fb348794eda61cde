"""pymunk's private C API, fenced in one place.

The simulation calls Chipmunk's C functions through pymunk's cffi handles (`pymunk._chipmunk`,
`Body._body`, `Shape._shape`, `Space._space`): the same calls pymunk's public methods make, without
their Python wrappers, which cost several times the calls themselves in the per-substep callbacks.
These names are not public, so they are checked once, at import: if the installed pymunk lacks one,
importing pmrobot fails with one message naming the pymunk version and the versions tested, instead
of an AttributeError deep inside a physics step. Tests hold every call here equal to pymunk's
public API.
"""

from __future__ import annotations

import pymunk

TESTED = ">=7.4,<7.5"
"""the pymunk versions these calls are tested with (pyproject.toml pins the same)"""

FUNCTIONS = (
    "cpShapePointQuery",
    "cpSpacePointQueryNearest",
    "cpBodyGetAngle",
    "cpBodySetAngle",
    "cpBodyGetPosition",
    "cpBodySetPosition",
    "cpBodyGetVelocity",
    "cpBodySetVelocity",
    "cpBodyGetAngularVelocity",
    "cpBodySetAngularVelocity",
    "cpBodyUpdatePosition",
    "cpSpaceSegmentQueryFirst",
    "cpSpaceStep",
)
HANDLES = ((pymunk.Body, "_body"), (pymunk.Shape, "_shape"), (pymunk.Space, "_space"))


def check(lib, handles_present: dict[str, bool]) -> None:
    """Raise ImportError naming what is missing from pymunk's private API, if anything is."""
    missing = [name for name in FUNCTIONS if not hasattr(lib, name)] + [name for name, ok in handles_present.items() if not ok]
    if missing:
        raise ImportError(
            f"pmrobot calls pymunk's C functions directly and needs pymunk {TESTED}; the installed pymunk "
            f"{pymunk.version} lacks {', '.join(missing)}. Install a tested version: pip install 'pymunk{TESTED}'"
        )


def _handles_present() -> dict[str, bool]:
    space = pymunk.Space()
    body = pymunk.Body(1, 1)
    shape = pymunk.Circle(body, 1)
    objects = {pymunk.Body: body, pymunk.Shape: shape, pymunk.Space: space}
    return {f"{cls.__name__}.{attr}": hasattr(objects[cls], attr) for cls, attr in HANDLES}


try:
    from pymunk._chipmunk import ffi, lib
except ImportError:  # pragma: no cover - depends on the installed pymunk
    check(object(), {})
check(lib, _handles_present())

NULL = ffi.NULL


def body_handle(body: pymunk.Body):
    """The C `cpBody *` of a pymunk body."""
    return body._body


def shape_handle(shape: pymunk.Shape):
    """The C `cpShape *` of a pymunk shape."""
    return shape._shape


def space_handle(space: pymunk.Space):
    """The C `cpSpace *` of a pymunk space."""
    return space._space
