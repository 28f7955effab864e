"""How a user's orientation file is to be read: its form and its conventions, validated once.

Conventions
    *Active* rotations (scipy's, the default) turn body coordinates into world coordinates: the
    quaternion q of a body's orientation rotates the world's axes onto the body's. *Passive*
    rotations (orix, MTEX, Bunge's Euler angles) map world (sample) coordinates to body (crystal)
    coordinates: the inverse. ``passive=True`` declares a file passive; its quaternions and
    matrices are inverted on reading (q -> q*, R -> Rᵀ), and outputs can be written back in the
    same convention.

    Euler angles in the passive sense are Bunge's: rotations of the *frame* about its own axes,
    first ``seq[0]`` by the first angle, that carry the world's frame onto the body's. The
    active rotation of the body is then scipy's intrinsic sequence of the same angles, and the
    passive orientation its inverse (orix's ``Orientation.from_euler``). So ``passive`` on Euler
    angles changes the convention of outputs, not the orientations read; a note says so.
    ``seq="bunge"`` is ZXZ, passive, in degrees (φ1, Φ, φ2).

Quaternion order
    A file without names for its columns (``.npy``, a CSV without a header) must say its order:
    ``scalar_first`` (w, x, y, z) or ``scalar_last`` (x, y, z, w; scipy's ``as_quat()``).
    Column names, where present, say it themselves.

Examples
--------
>>> o = ReadOptions(form="euler", seq="bunge")
>>> o.euler_sequence, o.angles_in_degrees, o.passive_data
('ZXZ', True, True)
>>> try:
...     ReadOptions(scalar_first=True, scalar_last=True)
... except InvalidInputError as err:
...     print(err)
scalar_first: give scalar_first=True or scalar_last=True, not both
"""

from __future__ import annotations

from dataclasses import dataclass

from routesearch.errors import InvalidInputError, mention, shown

__all__ = ["EULER_ALIASES", "FORMS", "ReadOptions"]

#: The forms an orientation file may hold.
FORMS = ("quaternions", "matrices", "euler", "ebsd")

#: Euler conventions by name: (scipy sequence, degrees, passive).
EULER_ALIASES: dict[str, tuple[str, bool, bool]] = {"bunge": ("ZXZ", True, True)}


@dataclass(frozen=True)
class ReadOptions:
    """The form and conventions of an orientation file (see the module docstring).

    Attributes
    ----------
    form : {"quaternions", "matrices", "euler", "ebsd"}
    seq : str or None
        Euler sequence (scipy's, e.g. ``"ZYZ"``, ``"xyz"``) or ``"bunge"``; Euler form only.
    degrees : bool
        Euler angles in degrees (implied by ``"bunge"``).
    scalar_first, scalar_last : bool
        Order of headerless quaternions; at most one.
    normalize : bool
        Accept quaternions off unit norm (matrices off orthonormal) and normalise them.
    passive : bool
        The file's rotations map world (sample) to body (crystal) coordinates.
    select : str or None
        Which pixels of an EBSD map to keep (see :mod:`routesearch.io.ebsd_files`).
    """

    form: str = "quaternions"
    seq: str | None = None
    degrees: bool = False
    scalar_first: bool = False
    scalar_last: bool = False
    normalize: bool = False
    passive: bool = False
    select: str | None = None

    def __post_init__(self) -> None:
        if self.form not in FORMS:
            raise InvalidInputError(
                f"unknown orientation form {shown(self.form)}; accepted: {', '.join(FORMS)}",
                param="form",
            )
        if self.scalar_first and self.scalar_last:
            raise InvalidInputError(
                f"give {mention('scalar_first')} or {mention('scalar_last')}, not both",
                param="scalar_first",
            )
        if self.form == "euler" and not self.seq:
            raise InvalidInputError(
                "Euler angles need a sequence such as ZYZ, xyz or bunge", param="seq"
            )
        if self.form != "euler" and (self.seq is not None or self.degrees):
            raise InvalidInputError(
                f"{mention('degrees')} and a sequence apply to Euler angles, not to {self.form}",
                param="degrees",
            )
        if self.form in ("euler", "matrices", "ebsd") and (self.scalar_first or self.scalar_last):
            raise InvalidInputError(
                f"{mention('scalar_first')} and {mention('scalar_last')} apply to quaternions, "
                f"not to {self.form}",
                param="scalar_first",
            )
        if self.form in ("euler", "ebsd") and self.normalize:
            raise InvalidInputError(
                f"{mention('normalize')} applies to quaternions and matrices, not to {self.form}",
                param="normalize",
            )
        if self.form == "ebsd" and self.passive:
            raise InvalidInputError(
                "an EBSD map says its convention itself (orix reads it as passive); drop "
                f"{mention('passive')}",
                param="passive",
            )
        if self.select is not None and self.form != "ebsd":
            raise InvalidInputError(
                f"{mention('select', None)} keeps pixels of an EBSD map (.ang, .ctf); this file "
                f"is read as {self.form}",
                param="select",
            )

    @property
    def euler_sequence(self) -> str | None:
        """The scipy sequence of the Euler angles (``"bunge"`` is ``"ZXZ"``)."""
        if self.seq is None:
            return None
        alias = EULER_ALIASES.get(self.seq.strip().lower())
        return alias[0] if alias else self.seq

    @property
    def angles_in_degrees(self) -> bool:
        """Whether the Euler angles are degrees (given, or implied by the convention's name)."""
        alias = EULER_ALIASES.get((self.seq or "").strip().lower())
        return self.degrees or bool(alias and alias[1])

    @property
    def passive_data(self) -> bool:
        """Whether the file's convention is passive (given, or implied by ``"bunge"``)."""
        alias = EULER_ALIASES.get((self.seq or "").strip().lower())
        return self.passive or bool(alias and alias[2])
