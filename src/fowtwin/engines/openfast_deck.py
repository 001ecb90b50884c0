"""OpenFAST decks per case: the base deck plus fowtwin's fragments in ``openfast_templates/``.

One case becomes one self-contained folder (DESIGN §3, the openfast-interface note §1, §5, §6
and §9)::

    <case_dir>/case.fst, case_ElastoDyn.dat, case_ServoDyn.dat, case_SeaState.dat, ...
    <case_dir>/case.Elev              wave elevation at the platform reference point (WaveMod 5)
    <case_dir>/case_SStC{1,2,3}.dat   the three vertical hull TMDs (ServoDyn SStC)
    <case_dir>/case_schedule.dat      ROSCO open-loop K/C schedule (scheduled TMDs only)
    <case_dir>/HydroData -> <base deck>/HydroData   (symbolic link; WAMIT files are not copied)

The deck is read once with ``openfast_io``'s reader and written per case with its writer; the
values fowtwin changes are applied as plain ``fst_vt`` edits from the YAML fragments and from
the case (time step, duration, wave file, TMD masses, K and C). The plain files fowtwin
writes itself (elevation, schedule) are in :mod:`fowtwin.engines.openfast_files`.

Start-up cost: the base deck is read once per work folder and each distinct DISCON file is
rendered once; the writer runs without rosco (:mod:`fowtwin.engines.openfast_base`).

TMD mass bookkeeping (surrogate-design note §2, option A): the TMD masses are taken out of the
platform ballast so that, with the TMDs locked, the system is exactly the base deck
(:func:`fowtwin.model.mass.ballast_without_tmds`, the booking the surrogate's model uses too).
The TMD weight then acts on the hull through the StC load
(``StC_Z_PreLd = "gravity"``).

Locked TMDs (a case with :func:`fowtwin.engines.locked_schedule`) are exactly that system:
the base deck's platform (ballast not reduced) with the StCs switched off
(``StC_DOF_MODE = 0``: no StC degree of freedom and no StC load).

End stops: every StC writes its vertical stops at ±``stroke_limit`` (``StC_Z_PSP``/``NSP``)
with the stop spring ``StC_Z_KS`` and damper ``StC_Z_CS``; OpenFAST's stop force acts past
them (``K_S (PSP - x)``, plus ``-C_S x'`` while moving outward) and is part of the TMD force
``SStCn_Fzl`` (so the stop force is ``K u + C u' - SStCn_Fzl``).
"""

from __future__ import annotations

import copy
import functools
import hashlib
import importlib.resources
import json
import logging
import math
import os
from dataclasses import asdict, dataclass
from pathlib import Path

from fowtwin import yaml_text
from fowtwin.deck import (
    base_deck_dir,
    read_stc_positions,
    rosco_discon_library,
    stc_stop_positions,
)
from fowtwin.engines import CHANNELS, TMDS
from fowtwin.engines.openfast_base import load_base_deck, write_deck_files
from fowtwin.engines.openfast_files import (
    elevation_file_rows,
    schedule_rows,
    stc_group_index,
    validate_elevation_file,
    write_elevation_file,
    write_schedule_file,
)
from fowtwin.errors import DeckError
from fowtwin.model.mass import ballast_without_tmds

__all__ = [
    "DECK_ROOT",
    "TEMPLATES_DIR",
    "DeckSettings",
    "base_deck",
    "deck_gravity",
    "output_channels",
    "write_case_deck",
]

logger = logging.getLogger(__name__)

#: fowtwin's OpenFAST fragments, package data (the repository's ``openfast_templates/`` links here).
TEMPLATES_DIR = Path(str(importlib.resources.files("fowtwin") / "openfast_templates"))

#: Root name of every generated case's files (``case.fst``, ``case.outb``, ...).
DECK_ROOT = "case"


#: OpenFAST module that owns each harvested channel (OutList placement).
_CHANNEL_MODULE = {
    "Wave1Elev": "SeaState",
    "PtfmSurge": "ElastoDyn",
    "PtfmSway": "ElastoDyn",
    "PtfmHeave": "ElastoDyn",
    "PtfmRoll": "ElastoDyn",
    "PtfmPitch": "ElastoDyn",
    "PtfmYaw": "ElastoDyn",
    "TwrBsMyt": "ElastoDyn",
    "PtfmTVxi": "ElastoDyn",
    "PtfmTVzi": "ElastoDyn",
    "PtfmRVyi": "ElastoDyn",
    "B1AddFxi": "HydroDyn",
    "B1AddFzi": "HydroDyn",
    "B1AddMyi": "HydroDyn",
    "B1WvsF2xi": "HydroDyn",
    "B1WvsF2zi": "HydroDyn",
    "B1WvsM2yi": "HydroDyn",
    **{f"SStC{n}_{q}": "ServoDyn" for n in TMDS for q in ("ZQ", "ZQD", "Fzi", "Fzl")},
}

#: Channels OpenFAST writes beyond CHANNELS at both fidelities: the TMD force along the
#: TMD's own axis (StC local z), which is exactly K u + C u' - m g, whereas the global
#: ``SStCn_Fzi`` also holds the projection of the local x reaction m (g sin(pitch) - a_x).
_TMD_AXIS_CHANNELS = tuple(f"SStC{n}_Fzl" for n in TMDS)

#: Extra channels written at full fidelity (the simplified model writes only CHANNELS): the
#: out-of-plane motions, and for the surrogate's validation (issue #12) the platform
#: velocities, the AddBQuad load (``B1Add*``) and the second-order wave load (``B1Wvs*2*``).
_FULL_EXTRA_CHANNELS = (
    "PtfmSway",
    "PtfmRoll",
    "PtfmYaw",
    "PtfmTVxi",
    "PtfmTVzi",
    "PtfmRVyi",
    "B1AddFxi",
    "B1AddFzi",
    "B1AddMyi",
    "B1WvsF2xi",
    "B1WvsF2zi",
    "B1WvsM2yi",
)

#: OutFileFmt codes (openfast-interface note §2): 1 text .out, 2 compressed .outb (16-bit),
#: 4 uncompressed float64 .outb (channel names cut at 10 characters).
OUTPUT_FORMATS = {"text": 1, "compressed": 2, "binary": 4}


@dataclass(frozen=True)
class DeckSettings:
    """Everything besides the case that determines a generated deck.

    Parameters
    ----------
    dt_full, dt_simplified : float
        Glue-code integration step of each fidelity; the case's output step must be a whole
        multiple of it. [s]
    second_order : bool
        Keep HydroDyn's second-order difference-frequency loads (``DiffQTF = 12`` of the
        deck); ``False`` switches every second-order term off.
    wind : bool
        Keep the deck's AeroDyn/InflowWind (steady 15 m/s); ``False`` = waves only.
    output_format : {"binary", "compressed", "text"}
        OpenFAST output file kind (``OutFileFmt`` 4, 2 or 1).
    wave_low_cutoff, wave_high_cutoff : float or None
        SeaState ``WvLowCOff``/``WvHiCOff`` applied to the supplied elevation; ``None`` for the
        high cut-off means the Nyquist frequency pi/WaveDT. [rad s-1]
    tmd_mass : float
        Mass of each hull TMD (taken out of the platform ballast; required). [kg]
    stc_files : tuple of str or None
        StC files that give the TMD positions (see :func:`fowtwin.deck.read_stc_positions`).
    deck_dir : str or None
        Base deck folder; ``None`` = rosco's IEA-15-240-RWT-UMaineSemi deck.
    templates_dir : str or None
        Folder of the YAML/StC fragments; ``None`` = :data:`TEMPLATES_DIR`.
    stroke_limit : float or None
        End-stop positions ±limit of the TMDs (``tmd.stroke_limit_m``); ``None`` = the
        template's stops (:func:`fowtwin.deck.stc_stop_positions`). [m]
    stop_stiffness, stop_damping : float
        Stop spring ``StC_Z_KS`` [N m-1] and damper ``StC_Z_CS`` [N s m-1]
        (``tmd.stop_stiffness``, ``tmd.stop_damping``); 0 and 0 = inactive stops.
    """

    tmd_mass: float
    dt_full: float = 0.025
    dt_simplified: float = 0.05
    second_order: bool = True
    wind: bool = False
    output_format: str = "binary"
    wave_low_cutoff: float = 0.0
    wave_high_cutoff: float | None = None
    stc_files: tuple[str, ...] | None = None
    deck_dir: str | None = None
    templates_dir: str | None = None
    stroke_limit: float | None = None
    stop_stiffness: float = 1.0e7
    stop_damping: float = 1.0e6

    def __post_init__(self):
        for name in ("dt_full", "dt_simplified", "tmd_mass"):
            value = getattr(self, name)
            if not (
                isinstance(value, (int, float)) and math.isfinite(value) and value > 0
            ):
                raise DeckError(
                    f"OpenFAST setting {name} must be a positive number, got {value!r}"
                )
        if self.output_format not in OUTPUT_FORMATS:
            raise DeckError(
                f"OpenFAST setting output_format must be one of {sorted(OUTPUT_FORMATS)}, "
                f"got {self.output_format!r}"
            )
        if self.stroke_limit is not None and not (
            isinstance(self.stroke_limit, (int, float))
            and math.isfinite(self.stroke_limit)
            and self.stroke_limit > 0
        ):
            raise DeckError(
                f"OpenFAST setting stroke_limit must be a positive number [m], got "
                f"{self.stroke_limit!r}"
            )
        for name in ("stop_stiffness", "stop_damping"):
            value = getattr(self, name)
            if not (
                isinstance(value, (int, float)) and math.isfinite(value) and value >= 0
            ):
                raise DeckError(
                    f"OpenFAST setting {name} must be a number >= 0, got {value!r}"
                )
        if not self.wave_low_cutoff >= 0:
            raise DeckError(
                f"OpenFAST setting wave_low_cutoff must be >= 0 [rad s-1], got "
                f"{self.wave_low_cutoff!r}"
            )
        if self.wave_high_cutoff is not None and not (
            self.wave_high_cutoff > self.wave_low_cutoff
        ):
            raise DeckError(
                f"OpenFAST setting wave_high_cutoff ({self.wave_high_cutoff!r} rad s-1) must "
                f"exceed wave_low_cutoff ({self.wave_low_cutoff!r} rad s-1)"
            )

    def glue_dt(self, fidelity):
        """Integration step of ``fidelity`` [s]."""
        return self.dt_full if fidelity == "full" else self.dt_simplified

    def digest(self):
        """SHA-256 of the settings and the template files (part of a finished case's stamp)."""
        h = hashlib.sha256(json.dumps(asdict(self), sort_keys=True).encode())
        for path in sorted(_templates_dir(self.templates_dir).iterdir()):
            if path.is_file():
                h.update(path.name.encode() + path.read_bytes())
        return h.hexdigest()


# --- pure helpers ----------------------------------------------------------------------------


def output_channels(fidelity):
    """Channels a case of ``fidelity`` writes.

    CHANNELS, the TMD forces along their axes ``SStCn_Fzl``, and at full fidelity also
    :data:`_FULL_EXTRA_CHANNELS`.
    """
    extra = _FULL_EXTRA_CHANNELS if fidelity == "full" else ()
    return CHANNELS + _TMD_AXIS_CHANNELS + extra


# --- base deck and templates -----------------------------------------------------------------


def _templates_dir(templates_dir):
    folder = Path(templates_dir) if templates_dir is not None else TEMPLATES_DIR
    if not folder.is_dir():
        raise DeckError(f"OpenFAST template folder {str(folder)!r} does not exist")
    return folder


@functools.cache
def _template(templates_dir, name):
    path = _templates_dir(templates_dir) / name
    if not path.is_file():
        raise DeckError(f"OpenFAST template {str(path)!r} is missing")
    data = yaml_text.safe_load(path.read_text(encoding="utf-8")) or {}
    if not isinstance(data, dict):
        raise DeckError(f"{path}: must map module names to {{key: value}} overrides")
    return data


def base_deck(deck_dir=None, templates_dir=None, cache_dir=None):
    """(fst_vt, StC template vt) of the base deck, read once per process and once per
    ``cache_dir`` (see :func:`fowtwin.engines.openfast_base.load_base_deck`).

    Raises
    ------
    DeckError
        If the deck or the templates cannot be read.
    """
    return load_base_deck(deck_dir, _templates_dir(templates_dir), cache_dir)


def deck_gravity(deck_dir=None, templates_dir=None, cache_dir=None):
    """Gravitational acceleration of the base deck's ``.fst`` (``Gravity``). [m s-2]"""
    vt, _ = base_deck(deck_dir, templates_dir, cache_dir)
    return float(vt["Fst"]["Gravity"])


# --- writing ---------------------------------------------------------------------------------


def _apply(vt, overrides, source):
    for module, values in overrides.items():
        if module not in vt or not isinstance(vt[module], dict):
            raise DeckError(f"{source}: unknown OpenFAST module {module!r}")
        for key, value in values.items():
            if key not in vt[module]:
                raise DeckError(f"{source}: {module} has no input {key!r}")
            vt[module][key] = copy.deepcopy(value)


def _set_outlist(vt, channels):
    from openfast_io.FAST_vars_out import FstOutput

    for flags in vt["outlist"].values():
        if isinstance(flags, dict):
            for name in flags:
                flags[name] = False
    for name in channels:
        module = _CHANNEL_MODULE[name]
        if name not in FstOutput[module]:
            raise DeckError(f"{name} is not an OpenFAST {module} output channel")
        vt["outlist"].setdefault(module, {})[name] = True


def _check_steps(case, dt):
    """Raise unless the case's output step and duration fit the integration step."""
    ratio = case.dt / dt
    if not (ratio >= 1 - 1e-9 and abs(ratio - round(ratio)) < 1e-6):
        raise DeckError(
            f"case {case.name}: output step dt = {case.dt} s must be a whole multiple of the "
            f"{case.fidelity} integration step {dt} s (engine.openfast.{case.fidelity}.dt)"
        )
    steps = case.tmax / case.dt
    if abs(steps - round(steps)) > 1e-6:
        raise DeckError(
            f"case {case.name}: duration {case.tmax} s must be a whole multiple of the "
            f"output step dt = {case.dt} s (OpenFAST's last output would fall short of TMax)"
        )


def _link_hydro_data(vt, case_dir, settings):
    """Point HydroDyn at the base deck's HydroData through a symbolic link (not copied)."""
    pot = [Path(p) for p in vt["HydroDyn"]["PotFile"]]
    link = case_dir / "HydroData"
    target = base_deck_dir(settings.deck_dir) / "HydroData"
    if link.is_symlink() or link.exists():
        if not (link.is_symlink() and Path(os.readlink(link)) == target):
            raise DeckError(f"{link} exists and is not a link to {target}")
    else:
        link.symlink_to(target, target_is_directory=True)
    vt["HydroDyn"]["PotFile"] = [f"HydroData/{p.name}" for p in pot]


def _set_ballast(vt, positions, tmd_mass):
    """The TMD masses come out of the platform ballast (option A)."""
    ed = vt["ElastoDyn"]
    ed.update(
        ballast_without_tmds(
            ed["PtfmMass"],
            (ed["PtfmCMxt"], ed["PtfmCMyt"], ed["PtfmCMzt"]),
            (ed["PtfmRIner"], ed["PtfmPIner"], ed["PtfmYIner"]),
            tmd_mass=tmd_mass,
            positions=positions,
            products=(ed["PtfmXYIner"], ed["PtfmYZIner"], ed["PtfmXZIner"]),
        )
    )


def _stops(settings):
    """(PSP, NSP) of the TMDs' end stops [m]: ±``stroke_limit`` or the template's."""
    if settings.stroke_limit is not None:
        return float(settings.stroke_limit), -float(settings.stroke_limit)
    path = _templates_dir(settings.templates_dir) / "hull_tmd_StC.dat"
    return stc_stop_positions(path)


def _set_tmds(vt, stc_template, case, positions, settings, case_dir, dt):
    """The three hull StCs at the case's first K and C, and for a schedule ROSCO's
    open-loop file and StC control groups; locked TMDs: StCs without a DOF."""
    sched = case.schedule
    scheduled = sched.sizes["time"] > 1
    k0 = sched["stiffness"].isel(time=0).sel(tmd=list(TMDS)).values
    c0 = sched["damping"].isel(time=0).sel(tmd=list(TMDS)).values
    psp, nsp = _stops(settings)
    stcs, names = [], []
    for i, n in enumerate(TMDS):
        stc = copy.deepcopy(stc_template)
        x, y, z = positions[i]
        stc.update(
            StC_P_X=float(x),
            StC_P_Y=float(y),
            StC_P_Z=float(z),
            StC_Z_M=float(settings.tmd_mass),
            StC_Z_PSP=psp,
            StC_Z_NSP=nsp,
            StC_Z_KS=float(settings.stop_stiffness),
            StC_Z_CS=float(settings.stop_damping),
            StC_CMODE=5 if scheduled else 0,
            StC_CChan=n if scheduled else 0,
            PrescribedForcesFile='"unused"',
        )
        if case.locked:  # no StC DOF and no StC load: the mass rides in the ballast
            stc.update(StC_DOF_MODE=0, StC_Z_DOF=False)
        else:
            stc.update(StC_Z_K=float(k0[i]), StC_Z_C=float(c0[i]))
        stcs.append(stc)
        names.append(f"{DECK_ROOT}_SStC{n}.dat")
    vt["SStC"] = stcs
    vt["ServoDyn"].update(NumSStC=len(stcs), SStCfiles=names)
    vt["ServoDyn"]["DLL_FileName"] = str(rosco_discon_library())
    if scheduled:
        _apply(
            vt,
            _template(settings.templates_dir, "discon_open_loop.yaml"),
            "discon_open_loop.yaml",
        )
        vt["DISCON_in"].update(
            OL_Filename=f"{DECK_ROOT}_schedule.dat",
            Ind_StructControl=list(range(2, 2 + 2 * len(TMDS))),
            StC_Group_N=2 * len(TMDS),
            StC_GroupIndex=stc_group_index(TMDS),
        )
        write_schedule_file(
            schedule_rows(sched, tmax=case.tmax, hold=dt / 2),
            case_dir / f"{DECK_ROOT}_schedule.dat",
        )


def write_case_deck(case, case_dir, settings, cache_dir=None):
    """Write the OpenFAST deck of one case into ``case_dir``.

    Parameters
    ----------
    case : fowtwin.engines.Case
        The case (elevation, TMD schedule, fidelity, output step, duration).
    case_dir : str or path-like
        Folder for the deck (created).
    settings : DeckSettings
        Engine settings.
    cache_dir : str or path-like, optional
        Folder of the base-deck and DISCON caches shared by the cases of a work folder
        (see :func:`base_deck`); ``None`` = ``<case_dir>/../.deck_cache``.

    Returns
    -------
    pathlib.Path
        The ``.fst`` file.

    Raises
    ------
    DeckError
        If the case's output step is not a whole multiple of the fidelity's integration step,
        a template is malformed, or a generated file breaks an OpenFAST rule.
    """
    case_dir = Path(case_dir)
    case_dir.mkdir(parents=True, exist_ok=True)
    if cache_dir is None:
        cache_dir = case_dir.resolve().parent / ".deck_cache"
    base_vt, stc_template = base_deck(
        settings.deck_dir, settings.templates_dir, cache_dir
    )
    vt = copy.deepcopy(base_vt)
    tdir = settings.templates_dir
    dt = settings.glue_dt(case.fidelity)
    _check_steps(case, dt)
    tmax = case.tmax

    _apply(vt, _template(tdir, "common.yaml"), "common.yaml")
    if not settings.wind:
        _apply(vt, _template(tdir, "waves_only.yaml"), "waves_only.yaml")
    if case.fidelity == "simplified":
        _apply(vt, _template(tdir, "simplified.yaml"), "simplified.yaml")
    _apply(vt, _template(tdir, "external_waves.yaml"), "external_waves.yaml")
    vt["Fst"].update(
        TMax=tmax,
        DT=dt,
        DT_Out=case.dt,
        OutFileFmt=OUTPUT_FORMATS[settings.output_format],
    )

    # waves: WaveMod 5 file next to the SeaState file
    rows, wave_dt, wave_tmax = elevation_file_rows(case.elevation, tmax)
    high = settings.wave_high_cutoff
    vt["SeaState"].update(
        WvKinFile=DECK_ROOT,
        WaveDT=wave_dt,
        WaveTMax=wave_tmax,
        WvLowCOff=settings.wave_low_cutoff,
        WvHiCOff=math.pi / wave_dt if high is None else high,
    )
    if not settings.second_order:
        vt["HydroDyn"].update(MnDrift=0, NewmanApp=0, DiffQTF=0, SumQTF=0)
    _link_hydro_data(vt, case_dir, settings)

    positions = read_stc_positions(settings.stc_files, settings.deck_dir)
    if not case.locked:  # locked TMDs: the base deck's ballast carries their mass
        _set_ballast(vt, positions, settings.tmd_mass)
    _set_tmds(vt, stc_template, case, positions, settings, case_dir, dt)
    _set_outlist(vt, output_channels(case.fidelity))

    write_deck_files(vt, case_dir, cache_dir, DECK_ROOT)
    elev = write_elevation_file(rows, case_dir / f"{DECK_ROOT}.Elev")
    validate_elevation_file(elev, wave_dt=wave_dt, wave_tmax=wave_tmax, tmax=tmax)
    return case_dir / f"{DECK_ROOT}.fst"
