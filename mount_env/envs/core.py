"""The environments' engine room: N mounts with actuators and observers, stepped together.

Both the single environment (:class:`~mount_env.envs.hydromount.HydroMountEnv`, N = 1) and
the batched one (:class:`~mount_env.envs.vector.HydroMountVectorEnv`) drive a
:class:`MountBatch`. A control step of a block of up to :data:`LANES` envs is one compiled
function, :func:`_step_block`: the valve commands of the step from the actions, then per
simulation step (``dt_sim = 1 / (control_rate * sim_multiple)``) the plant's step on every
env of the block at once (the formulas of :func:`mount_env.plant.plant_step`: dead time,
valve lag, backward-Euler chamber, exact mount discretisation, turbulent orifice loss, rubber
stiffening; the virtual rig runs that function; here in SIMD lanes, bit for bit the same
numbers, see the kernel's notes below), every ``sim_multiple`` steps the sensors (``x``,
``F_T``, ``p_a`` with Gaussian noise drawn at reset) and the observer, then the reward and
the observation rows. The observer is one of two (``EnvConfig.observer``): ``"states"``
(:func:`mount_env.estimation.ekf.gain_observer_step`'s update: the joint EKF with the
model's parameters held, its RK4 step precomputed as the linear map it is, its gains
computed once) or ``"joint"`` (the joint EKF's own compiled step,
:func:`mount_env.estimation.ekf._ekf_step`, slug states and the five unknown parameters,
with a covariance per env; :func:`_joint_step`). The joint observer's bundles are ``None``
with the states observer, and the kernel's joint code is chosen by their type when it is
compiled (:func:`_estimate_lanes` and its kin are overloads): the states observer's step
has no field more to unbox per call (each costs 0.1 us).

The data travel in named bundles (``typing.NamedTuple`` of arrays and floats, which numba
compiles to plain field loads, and which pickle and copy as the tuples they are):

==================  ==================================================================
bundle              what
==================  ==================================================================
``MountMatrices``   per-env mount discretisation and nonlinear coefficients (plant.py)
``ActuatorConsts``  valve and chamber constants of the time step (actuator.py)
``PlantState``      slug states and actuator states, per env (plant.py)
``Drive``           the episode's prescribed signals per env: excitation, engine phase
                    and frequency at every simulation sample, sensor noise per sensor sample
``ObserverConsts``  the observer's linear map and its precomputed gains
``JointObserver``   the joint observer (or None): per env its estimate, covariance,
                    scratch and restarts; its noise and initial covariance
``JointConsts``     the joint observer's model (mount_env.estimation.ekf), or None
``EnvState``        per env: simulation sample, fault, estimate, last measurements,
                    the reward's running mean, previous action
``ScoreConsts``     reward and observation constants
``StepOut``         per env: forces and commands of the step, observation, reward, flags
==================  ==================================================================

The envs are independent, so the batch runs on all cores (numba ``prange``) when it is large.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numba
import numpy as np
from numba import njit, prange, types
from numba.core import cgutils
from numba.extending import intrinsic, overload

from ..actuator import (
    LANE_DT,
    LANE_P,
    LANE_P0,
    LANE_PVAC,
    LANE_ROWS,
    LANE_S,
    LANE_TODO,
    UNIT_FIELDS,
    ActuatorConsts,
    FlowConsts,
    chamber_solve_lanes,
    check_unit,
    set_unit,
    valve_move,
)
from ..errors import ConfigError
from ..estimation.ekf import (
    N_SLUG,
    N_STATE,
    JointModel,
    _ekf_step,
    _healthy,
    observer_gains,
    observer_matrices,
)
from ..estimation.result import load_result
from ..params import ActuatorParams, MountParams, NonlinearParams, resolve_config
from ..plant import (
    COEF_C,
    COEF_CQ,
    COEF_D,
    COEF_G0,
    COEF_G1,
    COEF_GW,
    COEF_KRB,
    COEF_PHI,
    LANES,
    N_COEF,
    MountMatrices,
    PlantState,
    mount_row,
    orifice_force,
    transmitted,
)
from ..scenarios import RPM_PER_HZ, EngineDraw, draw, realise_into
from ..validation import MAX_BATCH_SAMPLES, check_samples
from .config import EnvConfig
from .observation import (
    F2_SCALE,
    OBS_ACTION,
    OBS_BOUND,
    OBS_COS2,
    OBS_COS4,
    OBS_F2,
    OBS_F_T,
    OBS_P,
    OBS_SIN2,
    OBS_SIN4,
    OBS_X,
    SLUG_SCALE,
    X_SCALE,
    action_size,
    obs_dim,
)

__all__ = ["EnvConfig", "MountBatch", "FAULTS", "PREROLL", "ACTION_KINDS", "TABLE"]

#: Reasons a step can end an episode with ``terminated=True``.
FAULTS = {1: "non-finite plant state", 2: "observer diverged"}
PREROLL = 0.2  # s simulated before t = 0 so that episodes start in steady state
#: Action types and the code the kernel knows them by.
ACTION_KINDS = {"continuous": 0, "onoff": 1, "cycle": 2}
#: The widest log-normal randomisation ``randomize="sigma"`` takes: scale x relative sigma.
SIGMA_SPREAD_MAX = 1.0
#: Batches at least this large run on all cores.
PARALLEL_MIN_ENVS = 64

#: The joint observer (``observer="joint"``): 1-sigma of each log-parameter at the episode's
#: start (the model's value; 0.2: about 20 %), its random walk [1/sqrt(s)] (so that it can
#: track: the parameters' variance grows by JOINT_WALK^2 per second where the data do not
#: hold them), and how far a log-parameter may go from the model's before the filter counts
#: as diverged (ln 100, a factor 100 either way, the identification's bound too).
JOINT_PRIOR_SIGMA = 0.2
JOINT_WALK = 0.05
JOINT_RUNAWAY = math.log(100.0)
#: Rows of ``JointObserver.work`` (per env) the joint EKF's step uses as scratch: ``M``, ``D``,
#: ``dk``, ``MP`` (4 rows each), ``sv`` (5 rows, 5 columns used), ``g`` (2 rows).
JOINT_WORK_ROWS = 23


#: Columns of ``Drive.signals``: engine displacement [m], 2nd-order phase [rad] and frequency [Hz].
SIG_X, SIG_PHASE, SIG_F2 = 0, 1, 2
#: Columns of ``Drive.noise``: sensor noise of ``x`` [m], ``F_T`` [N] and ``p_a`` [Pa].
NOISE_X, NOISE_F, NOISE_P = 0, 1, 2


class Drive(NamedTuple):
    """The prescribed signals of each env's episode.

    ``signals`` (N, T+1, 3): at every simulation sample from the start of the pre-roll, the
    engine displacement, the 2nd-order phase and frequency (columns ``SIG_*``); ``noise``
    (N, M+1, 3): at every sensor sample, the noise of the three sensors (columns ``NOISE_*``).
    A sample's values lie side by side in memory, as the step reads them. ``t`` (T+1,): the
    time [s] of every simulation sample, the same for every env (0 at the pre-roll's end)."""

    signals: np.ndarray
    noise: np.ndarray
    t: np.ndarray

    @property
    def x(self) -> np.ndarray:
        """(N, T+1) engine displacement [m] (a view)."""
        return self.signals[..., SIG_X]

    @property
    def phase(self) -> np.ndarray:
        """(N, T+1) 2nd-order engine phase [rad] (a view)."""
        return self.signals[..., SIG_PHASE]

    @property
    def f2(self) -> np.ndarray:
        """(N, T+1) 2nd-order engine frequency [Hz] (a view)."""
        return self.signals[..., SIG_F2]


class ObserverConsts(NamedTuple):
    """The observer: ``z <- Fz z + Gz [x0, x1, f0, f1]`` then the update with gain ``K[m]``
    at sensor sample ``m`` (``HH`` the measurement map), every ``multiple`` simulation steps
    (the sensor samples the joint observer uses too)."""

    Fz: np.ndarray
    Gz: np.ndarray
    HH: np.ndarray
    K: np.ndarray
    multiple: int


class JointObserver(NamedTuple):
    """The joint observer (``observer="joint"``; ``None`` with the states observer).

    Per env, updated in place: ``xi`` (N, 9) its estimate (slug states, then the
    log-parameters of :data:`~mount_env.estimation.ekf.PARAM_NAMES` relative to the
    model's), ``P`` (N, 9, 9) its covariance, ``work`` (N, JOINT_WORK_ROWS, 9) its step's
    scratch, ``resets`` (N,) its restarts in the episode. Its constants: the joint EKF's step
    (:func:`mount_env.estimation.ekf._ekf_step`, its model a
    :class:`~mount_env.estimation.ekf.JointConsts` passed beside) over ``dt`` [s] with
    process noise ``Q`` (9, 9) and measurement noise ``R`` [N^2], from ``P0`` (9, 9) at each
    episode's start and at a restart (:func:`_joint_step`), a restart where a
    log-parameter leaves ``+/- runaway``. ``EnvState.z_hat`` is a copy of ``xi[:, :4]``."""

    xi: np.ndarray
    P: np.ndarray
    work: np.ndarray
    resets: np.ndarray
    Q: np.ndarray
    P0: np.ndarray
    R: float
    dt: float
    runaway: float


class EnvState(NamedTuple):
    """Per env, updated in place: ``k_sim`` (N,) simulation sample, ``fault`` (N,) (0: none,
    else a key of :data:`FAULTS`), ``z_hat`` (N, 4) the observer's slug-state estimate,
    ``meas`` (N, 3) the last measured ``[x, F_air, F_T]``, ``F_mean`` (N,) the reward's
    running mean of ``F_T``, ``a_prev`` (N, k) the previous action as the observation sees it;
    and of the episode's scenario: ``end`` (N,) its last simulation sample (pre-roll
    included), ``F_ref`` (N,) its passive RMS force [N]."""

    k_sim: np.ndarray
    fault: np.ndarray
    z_hat: np.ndarray
    meas: np.ndarray
    F_mean: np.ndarray
    a_prev: np.ndarray
    end: np.ndarray
    F_ref: np.ndarray


class ScoreConsts(NamedTuple):
    """Constants of the commands, the reward and the observation (see the env docs)."""

    kind: int  # ACTION_KINDS
    du_scale: float  # action change -> command change (0.5 on the [-1, 1] scale, 1 on/off)
    lam: float  # weight of the valve-activity penalty
    beta: float  # weight of the running mean per simulation sample (0: no mean removed)
    p_atm: float
    p_vac: float
    A_a: float
    slug_scale: np.ndarray  # (4,)
    x_scale: float
    f2_scale: float
    bound: float


#: Rows of ``StepOut.table``, a number per env in each: the step's reward, whether it
#: terminated, was truncated, how many simulation samples it had, and at its end the valve
#: position, the chamber pressure [Pa], the step's mean valve command, the 2nd-order phase
#: [rad] and frequency [Hz], the simulation sample and its time [s]; then the true slug
#: state (4 rows) and the estimate's error (4) from ``TAB_Z_TRUE`` and ``TAB_EKF_ERROR`` on,
#: and the joint observer's restarts in the episode (``TAB_RESETS``).
TABLE = ("reward", "terminated", "truncated", "n_sub", "valve", "p_a", "u", "phase", "f2", "k_sim", "t")
(TAB_REWARD, TAB_TERMINATED, TAB_TRUNCATED, TAB_N_SUB, TAB_VALVE, TAB_P_A, TAB_U, TAB_PHASE, TAB_F2,
 TAB_K_SIM, TAB_T) = range(11)
TAB_Z_TRUE, TAB_EKF_ERROR, TAB_RESETS, TAB_WIDTH = 11, 15, 19, 20


class StepOut(NamedTuple):
    """What a step gives per env: ``F`` (N, S) ``F_T`` at each simulation sample (0 past the
    env's ``TAB_N_SUB`` samples), ``u`` (N, S) the valve command over it (the ``TAB_N_SUB``
    first valid per row), ``t`` and ``phase`` (N, S) the time [s] and 2nd-order phase [rad]
    of the samples that follow the step's first (those past the episode buffers' end the
    last one's), ``obs`` (N, d), and ``table`` (TAB_WIDTH, N), the rest as :data:`TABLE`
    names its rows: a row per quantity, so that one quantity over the envs is contiguous (the
    batched env hands out rows as they are; with a row per env, a copy of one quantity over
    4096 envs read every cache line of the table). Few arrays: each costs its unboxing on
    every call of the compiled step."""

    F: np.ndarray
    u: np.ndarray
    t: np.ndarray
    phase: np.ndarray
    obs: np.ndarray
    table: np.ndarray

    @property
    def n_sub(self) -> np.ndarray:
        return self.table[TAB_N_SUB].astype(np.int64)

    @property
    def reward(self) -> np.ndarray:
        return self.table[TAB_REWARD]

    @property
    def terminated(self) -> np.ndarray:
        return self.table[TAB_TERMINATED] != 0.0

    @property
    def truncated(self) -> np.ndarray:
        return self.table[TAB_TRUNCATED] != 0.0


# ---------------------------------------------------------------------------- kernel
#
# The envs are stepped in blocks of LANES, each block's numbers held column by column in a
# scratch array (rows x LANES), the sub-step loop outside the loop over the block's envs:
# the plant's arithmetic of a sub-step is then one loop over the envs with no branch, which
# compiles to SIMD code, and the envs' chains of dependent operations (the chamber's Newton
# solve above all: divisions and square roots, each waiting on the one before) overlap
# instead of waiting in turn. The arithmetic is the plant's own scalar formulas
# (mount_env.plant, mount_env.actuator) in their order of operations; IEEE arithmetic is not
# reordered in SIMD lanes, so an env's numbers do not depend on its block (the batched env
# equals the single one bit for bit).
#
# Every helper that takes arrays is called once per block (or per block and sub-step), never
# once per env: numba counts the references of each array a compiled call is passed, on
# entry and exit (two atomic operations per array, a few ns each), which on the bundles
# cost more than the physics did. The block's step itself (_step_block) counts none: it is
# compiled without numba's reference counting (_nrt=False) and its scratch lives on its
# stack (_scratch), so that the views it takes of the bundles' arrays and of its scratch
# (numba counts a reference for each, and most of these counts span a loop, where numba's
# pruning of counted pairs does not reach) cost no atomic operation. perf showed those at
# 11 % of the step's time, about 130 of them for each block and control step.


#: Rows of a block's scratch (N_ROWS, LANES), a column per env: the slug states (4), the
#: chamber pressure, valve position and lag, the sub-step's displacements at its two ends,
#: its command (after the dead time), whether the env moves in it, its F_T; the mount's
#: coefficients (mount_env.plant.COEF_*, from MountMatrices.lanes); the measurements of a
#: sensor sample; the chamber solve's rows (mount_env.actuator.LANE_*) from ROW_SOLVE on.
(ROW_Z, ROW_P, ROW_VALVE, ROW_LAG, ROW_X0, ROW_X1, ROW_U, ROW_ACT, ROW_F) = (0, 4, 5, 6, 7, 8, 9, 10, 11)
ROW_COEF = 12  # N_COEF rows: the mount's coefficients, rows mount_env.plant.COEF_* from here
ROW_MEAS = ROW_COEF + N_COEF  # 3 rows: the measured x, F_air, F_T at a sensor sample
ROW_SOLVE = ROW_MEAS + 3
N_ROWS = ROW_SOLVE + LANE_ROWS
#: Rows of a block's integer scratch (3, LANES): the sub-steps each env is to take, and
#: took; the sensor sample the env's sub-step just ended on (0: none).
LROW_TODO, LROW_DONE, LROW_SENSE = 0, 1, 2


@intrinsic
def _scratch(typingctx):
    """A block's scratch: numbers (N_ROWS, LANES) and counts (3, LANES), on the stack of
    the function that runs the lanes' loops (not cleared: every number the step reads it
    writes first; no memory to manage, so a function compiled without reference counting
    can have it). Its shape is a constant to the compiler, which proves the rows' accesses
    independent and compiles the loops to SIMD code (with the shape of an array passed in,
    it does not). The arrays must not outlive that function: none of the kernel's does
    (they are never returned or stored)."""
    numbers, counts = types.Array(types.float64, 2, "C"), types.Array(types.int64, 2, "C")

    def codegen(context, builder, sig, args):
        intp = functools.partial(context.get_constant, types.intp)
        arrays = []
        for ty, rows in ((numbers, N_ROWS), (counts, 3)):
            ary = context.make_array(ty)(context, builder)
            item = context.get_abi_sizeof(context.get_data_type(ty.dtype))
            data = cgutils.alloca_once(builder, context.get_data_type(ty.dtype), size=rows * LANES)
            data.align = 64  # a cache line
            context.populate_array(ary, data=data, shape=[intp(rows), intp(LANES)],
                                   strides=[intp(item * LANES), intp(item)], itemsize=intp(item), meminfo=None)
            arrays.append(ary._getvalue())
        return context.make_tuple(builder, sig.return_type, arrays)

    return types.Tuple((numbers, counts))(), codegen


@njit(cache=True, inline="always")
def _commands_lanes(i0, nb, actions, move, sc, drive, es, u, multiple, L):
    """Envs ``i0 .. i0 + nb - 1``: the actions clipped (continuous and cycle: to [-1, 1],
    kept so, and so stored in ``es.a_prev`` by the score), the valve command of each
    simulation sample of the step into row ``i`` of ``u``, their number into
    ``L[LROW_TODO]`` (0 where ``move`` is False)."""
    two_pi = 2.0 * math.pi
    for e in range(nb):
        i = i0 + e
        if sc.kind != 1:
            for c in range(actions.shape[1]):
                actions[i, c] = min(max(actions[i, c], -1.0), 1.0)
        if not move[i]:
            L[LROW_TODO, e] = 0
            continue
        if sc.kind == 0:
            v = 0.5 * (actions[i, 0] + 1.0)
            for j in range(multiple):
                u[i, j] = v
            L[LROW_TODO, e] = multiple
            continue
        if sc.kind == 1:
            for j in range(multiple):
                u[i, j] = actions[i, 0]
            L[LROW_TODO, e] = multiple
            continue
        # cycle: from now to the first sample whose phase reaches the next whole period
        duty, offset = 0.5 * (actions[i, 0] + 1.0), 0.5 * (actions[i, 1] + 1.0)
        k = es.k_sim[i]
        target = two_pi * (math.floor(drive.signals[i, k, SIG_PHASE] / two_pi) + 1.0)
        end = k + 1
        while end < es.end[i] and drive.signals[i, end, SIG_PHASE] < target:
            end += 1
        n = min(end - k, u.shape[1])
        for j in range(n):
            frac = drive.signals[i, k + j, SIG_PHASE] / two_pi - offset
            frac -= math.floor(frac)
            u[i, j] = 1.0 if frac < duty else 0.0
        L[LROW_TODO, e] = n


@njit(cache=True, inline="always")
def _joint_step(i, x0, x1, f0, f1, y, jo, jc, es):
    """The joint EKF's step for env ``i`` (inputs ``x``, ``F_air`` linear over the sensor
    interval, measured ``F_T`` ``y``), its slug states copied to ``es.z_hat[i]``.

    Where it diverges (a non-finite innovation, state or variance, ``S`` or a variance not
    positive, or a log-parameter further than ``jo.runaway`` from the model's) it restarts
    rather than ending the episode: the parameters back to the model's, the covariance to
    ``jo.P0``, the slug states kept where finite (else 0) with a variance at least their
    square (they come from the diverged filter: kept with ``P0``'s few-tenths-of-a-scale
    spread, a wrong one is taken for the truth and the parameters run away again, measured);
    ``jo.resets[i]`` counts it."""
    xi, P, w = jo.xi[i], jo.P[i], jo.work[i]
    innov, S = _ekf_step(xi, P, x0, x1, f0, f1, y, jo.dt, jc, jo.Q, jo.R,
                         w[0:4], w[4:8], w[8:12], w[12:16], w[16:21], w[21:23])
    ok = _healthy(xi, P, innov, S)
    for r in range(N_STATE):
        ok = ok and P[r, r] > 0.0
        if r >= N_SLUG:
            ok = ok and abs(xi[r]) <= jo.runaway
    if not ok:
        finite = True
        for r in range(N_SLUG):
            finite = finite and math.isfinite(xi[r] * xi[r])  # (its square is its variance below)
        for r in range(N_STATE):
            if r >= N_SLUG or not finite:
                xi[r] = 0.0
            for c in range(N_STATE):
                P[r, c] = jo.P0[r, c]
        for r in range(N_SLUG):  # a kept slug state is as uncertain as it is large
            P[r, r] = max(P[r, r], xi[r] * xi[r])
        jo.resets[i] += 1
    for r in range(N_SLUG):
        es.z_hat[i, r] = xi[r]


def _estimate_lanes(i0, nb, W, L, oc, jo, jc, es):
    """The observer's step on the sensor samples of the block's envs (from ``i0``, ``nb``
    of them) whose sub-step just ended on one (lane ``e``: sample ``L[LROW_SENSE, e]``, 0
    for none; the measured ``x``, ``F_air``, ``F_T`` in rows ``ROW_MEAS``): the states
    observer (``jo`` None; an env where it diverges gets ``es.fault = 2``) or the joint one
    (which restarts instead, :func:`_joint_step`); chosen when compiled."""
    raise NotImplementedError("compiled only (an overload)")


def _states_lanes(i0, nb, W, L, oc, jo, jc, es):
    Fz, G, HH, K, zh = oc.Fz, oc.Gz, oc.HH, oc.K, es.z_hat
    for e in range(nb):
        i = i0 + e
        m = L[LROW_SENSE, e]
        if m == 0:
            continue
        x_m, fa_m, F_m = W[ROW_MEAS, e], W[ROW_MEAS + 1, e], W[ROW_MEAS + 2, e]
        # gain_observer_step(es.z_hat[i], x0, x1, f0, f1, y, Fz, G, HH, K[m - 1]), its
        # arithmetic in its order, written out: a call per env would cost the reference
        # counts of its five arrays, more than the update itself
        x0, x1, f0, f1, y = es.meas[i, 0], x_m, es.meas[i, 1], fa_m, F_m
        z0, z1, z2, z3 = zh[i, 0], zh[i, 1], zh[i, 2], zh[i, 3]
        for r in range(4):
            zh[i, r] = (
                G[r, 0] * x0 + G[r, 1] * x1 + G[r, 2] * f0 + G[r, 3] * f1
                + Fz[r, 0] * z0 + Fz[r, 1] * z1 + Fz[r, 2] * z2 + Fz[r, 3] * z3
            )
        h = HH[0] * x1 + HH[1] * zh[i, 0] + HH[2] * zh[i, 1] + HH[3] * zh[i, 2] + HH[4] * zh[i, 3]
        innov = y - h
        for r in range(4):
            zh[i, r] += K[m - 1, r] * innov
        es.meas[i, 0] = x_m
        es.meas[i, 1] = fa_m
        es.meas[i, 2] = F_m
        ok = math.isfinite(innov)
        for r in range(4):
            ok = ok and math.isfinite(zh[i, r])
        if not ok:
            es.fault[i] = 2


def _joint_lanes(i0, nb, W, L, oc, jo, jc, es):
    for e in range(nb):
        i = i0 + e
        if L[LROW_SENSE, e] == 0:
            continue
        x_m, fa_m, F_m = W[ROW_MEAS, e], W[ROW_MEAS + 1, e], W[ROW_MEAS + 2, e]
        _joint_step(i, es.meas[i, 0], x_m, es.meas[i, 1], fa_m, F_m, jo, jc, es)
        es.meas[i, 0] = x_m
        es.meas[i, 1] = fa_m
        es.meas[i, 2] = F_m


@overload(_estimate_lanes, inline="always")
def _estimate_lanes_impl(i0, nb, W, L, oc, jo, jc, es):
    return _states_lanes if isinstance(jo, types.NoneType) else _joint_lanes


def _joint_rows(i0, nb, jo, obs, start):
    """The joint observer's parameter rows of envs ``i0 .. i0 + nb - 1``, ``p_hat / p_model
    - 1 = exp(theta) - 1``, into ``obs`` from column ``start`` (none without a joint
    observer)."""
    raise NotImplementedError("compiled only (an overload)")


def _write_joint_rows(i0, nb, jo, obs, start):
    for i in range(i0, i0 + nb):
        for j in range(N_STATE - N_SLUG):
            obs[i, start + j] = math.expm1(jo.xi[i, N_SLUG + j])


def _no_joint_rows(i0, nb, jo, obs, start):
    pass


@overload(_joint_rows, inline="always")
def _joint_rows_impl(i0, nb, jo, obs, start):
    return _no_joint_rows if isinstance(jo, types.NoneType) else _write_joint_rows


def _joint_resets(i, jo):
    """The joint observer's restarts in env ``i``'s episode (0 without one)."""
    raise NotImplementedError("compiled only (an overload)")


def _count_resets(i, jo):
    return jo.resets[i]


def _no_resets(i, jo):
    return 0


@overload(_joint_resets, inline="always")
def _joint_resets_impl(i, jo):
    return _no_resets if isinstance(jo, types.NoneType) else _count_resets


@njit(cache=True, inline="always")
def _load_lanes(i0, nb, mm, ac, ps, es, W, L):
    """The block's plants into the scratch (see :data:`ROW_Z`); returns the most sub-steps
    an env of the block is to take (none for an env at a fault)."""
    n_max = 0
    for e in range(nb):
        i = i0 + e
        if es.fault[i] != 0:
            L[LROW_TODO, e] = 0
        L[LROW_DONE, e] = 0
        n_max = max(n_max, L[LROW_TODO, e])
        for r in range(4):
            W[ROW_Z + r, e] = ps.z[i, r]
        W[ROW_P, e] = ps.p_a[i]
        W[ROW_VALVE, e] = ps.valve[i]
        W[ROW_LAG, e] = ps.lag[i]
        W[ROW_SOLVE + LANE_DT, e] = ac.dt * ps.speed[i]
        W[ROW_SOLVE + LANE_PVAC, e] = ps.p_vac[i]
    # the mounts' coefficients: a block's lie together (MountMatrices.lanes), so that where
    # the envs lie in one block of the layout (every caller's case: blocks start at multiples
    # of LANES, a single env is one lane) this is a plain copy, which compiles to SIMD code
    # (an index and a remainder per number: perf put 12 % of the step there)
    b, e0 = i0 // LANES, i0 % LANES
    if e0 + nb <= LANES:
        src = mm.lanes[b]
        for r in range(N_COEF):
            for e in range(nb):
                W[ROW_COEF + r, e] = src[r, e0 + e]
    else:
        for r in range(N_COEF):
            for e in range(nb):
                i = i0 + e
                W[ROW_COEF + r, e] = mm.lanes[i // LANES, r, i % LANES]
    return n_max


@njit(cache=True, inline="always")
def _store_lanes(i0, nb, ps, W):
    """The scratch back into the block's plants."""
    for e in range(nb):
        i = i0 + e
        for r in range(4):
            ps.z[i, r] = W[ROW_Z + r, e]
        ps.p_a[i] = W[ROW_P, e]
        ps.valve[i] = W[ROW_VALVE, e]


@njit(cache=True, inline="always")
def _mount_lanes(nb, A_a, p_atm, W):
    """The mount's sub-step in every lane (:func:`mount_env.plant.plant_step`'s formulas),
    the chamber solved (``ROW_SOLVE + LANE_P``): ``F_T`` into ``ROW_F``; the state of the
    lanes that move (``ROW_ACT``) updated. No branch but selects: SIMD code."""
    R = ROW_COEF
    for e in range(nb):
        act = W[ROW_ACT, e] != 0.0
        p1 = W[ROW_SOLVE + LANE_P, e]
        f0 = A_a * (p_atm - W[ROW_P, e])
        f1 = A_a * (p_atm - p1)
        x0, x1 = W[ROW_X0, e], W[ROW_X1, e]
        z0, z1, z2, z3 = W[ROW_Z, e], W[ROW_Z + 1, e], W[ROW_Z + 2, e], W[ROW_Z + 3, e]
        w0 = orifice_force(W[R + COEF_CQ, e], z1)
        w1 = orifice_force(W[R + COEF_CQ + 1, e], z3)
        n0 = mount_row(W[R + COEF_G0 + 0, e], W[R + COEF_G0 + 1, e], W[R + COEF_G1 + 0, e],
                       W[R + COEF_G1 + 1, e], W[R + COEF_GW + 0, e], W[R + COEF_GW + 1, e],
                       W[R + COEF_PHI + 0, e], W[R + COEF_PHI + 1, e], W[R + COEF_PHI + 2, e],
                       W[R + COEF_PHI + 3, e], x0, f0, x1, f1, w0, w1, z0, z1, z2, z3)
        n1 = mount_row(W[R + COEF_G0 + 2, e], W[R + COEF_G0 + 3, e], W[R + COEF_G1 + 2, e],
                       W[R + COEF_G1 + 3, e], W[R + COEF_GW + 2, e], W[R + COEF_GW + 3, e],
                       W[R + COEF_PHI + 4, e], W[R + COEF_PHI + 5, e], W[R + COEF_PHI + 6, e],
                       W[R + COEF_PHI + 7, e], x0, f0, x1, f1, w0, w1, z0, z1, z2, z3)
        n2 = mount_row(W[R + COEF_G0 + 4, e], W[R + COEF_G0 + 5, e], W[R + COEF_G1 + 4, e],
                       W[R + COEF_G1 + 5, e], W[R + COEF_GW + 4, e], W[R + COEF_GW + 5, e],
                       W[R + COEF_PHI + 8, e], W[R + COEF_PHI + 9, e], W[R + COEF_PHI + 10, e],
                       W[R + COEF_PHI + 11, e], x0, f0, x1, f1, w0, w1, z0, z1, z2, z3)
        n3 = mount_row(W[R + COEF_G0 + 6, e], W[R + COEF_G0 + 7, e], W[R + COEF_G1 + 6, e],
                       W[R + COEF_G1 + 7, e], W[R + COEF_GW + 6, e], W[R + COEF_GW + 7, e],
                       W[R + COEF_PHI + 12, e], W[R + COEF_PHI + 13, e], W[R + COEF_PHI + 14, e],
                       W[R + COEF_PHI + 15, e], x0, f0, x1, f1, w0, w1, z0, z1, z2, z3)
        W[ROW_F, e] = transmitted(W[R + COEF_D, e], W[R + COEF_D + 1, e], W[R + COEF_KRB, e], W[R + COEF_C, e],
                                  W[R + COEF_C + 1, e], W[R + COEF_C + 2, e], W[R + COEF_C + 3, e],
                                  x1, f1, n0, n1, n2, n3)
        # (selects between numbers loaded either way: a load in one branch only keeps the
        # compiler from SIMD code)
        p0, s0, s1 = W[ROW_P, e], W[ROW_VALVE, e], W[ROW_SOLVE + LANE_S, e]
        W[ROW_Z, e] = n0 if act else z0
        W[ROW_Z + 1, e] = n1 if act else z1
        W[ROW_Z + 2, e] = n2 if act else z2
        W[ROW_Z + 3, e] = n3 if act else z3
        W[ROW_P, e] = p1 if act else p0
        W[ROW_VALVE, e] = s1 if act else s0


@njit(cache=True, inline="always")
def _advance_lanes(i0, nb, U, F_out, row0, mm, ac, ps, drive, oc, jo, jc, es, W, L):
    """Advance the block's envs ``i0 .. i0 + nb - 1`` by ``L[LROW_TODO, e]`` simulation
    steps each (lane ``e``: env ``i0 + e``) with commands ``U[i - row0]``; ``F_T`` of each
    into ``F_out[i - row0]``, the steps simulated into ``L[LROW_DONE]``. An env stops at a
    fault (``es.fault[i]`` set), and one at a fault does not move.

    Each sub-step is the plant's (:func:`mount_env.plant.plant_step`: dead time, valve lag,
    backward-Euler chamber, the mount with the air force linear over the step and the
    orifice loss held from its start), then the fault check and, on a sensor sample, the
    observer (:func:`_estimate_lanes`). The helpers that take the scratch alone run once
    per sub-step; the lanes' loops over the bundles' arrays are written here (a helper
    taking them would count their references once per sub-step)."""
    n_max = _load_lanes(i0, nb, mm, ac, ps, es, W, L)
    fc = FlowConsts(ac.p_atm, ac.p_vac, ac.C, ac.rho_0, ac.b, ac.one_b, ac.r0, ac.lin_slope, ac.gain)
    for j in range(n_max):
        for e in range(nb):  # the sub-step's inputs; the dead time's ring buffer
            i = i0 + e
            act = j < L[LROW_TODO, e] and es.fault[i] == 0
            W[ROW_ACT, e] = 1.0 if act else 0.0
            L[LROW_SENSE, e] = 0
            if act:
                k = es.k_sim[i]
                W[ROW_X0, e] = drive.signals[i, k, SIG_X]
                W[ROW_X1, e] = drive.signals[i, k + 1, SIG_X]
                u = U[i - row0, j]
                if ac.delay_steps > 0:
                    h = ps.head[i]
                    u_now = ps.pending[i, h]
                    ps.pending[i, h] = u
                    ps.head[i] = (h + 1) % ac.delay_steps
                    u = u_now
                W[ROW_U, e] = u
        for e in range(nb):  # SIMD: the valve, the chamber solve's inputs
            W[ROW_SOLVE + LANE_S, e] = valve_move(W[ROW_VALVE, e], W[ROW_U, e], W[ROW_LAG, e])
            W[ROW_SOLVE + LANE_P0, e] = W[ROW_P, e]
            W[ROW_SOLVE + LANE_TODO, e] = W[ROW_ACT, e]
        chamber_solve_lanes(W, ROW_SOLVE, nb, fc, ac.atol, ac.max_iter)
        _mount_lanes(nb, ac.A_a, ac.p_atm, W)
        sensing = False
        for e in range(nb):  # the forces, the steps taken, the faults, the sensor samples
            if W[ROW_ACT, e] == 0.0:
                continue
            i = i0 + e
            F = W[ROW_F, e]
            F_out[i - row0, j] = F
            es.k_sim[i] += 1
            L[LROW_DONE, e] = j + 1
            if not (math.isfinite(F) and math.isfinite(W[ROW_P, e])):
                es.fault[i] = 1
            elif es.k_sim[i] % oc.multiple == 0:  # a sensor sample: the measurements
                m = es.k_sim[i] // oc.multiple
                W[ROW_MEAS, e] = W[ROW_X1, e] + drive.noise[i, m, NOISE_X]
                W[ROW_MEAS + 1, e] = ac.A_a * (ac.p_atm - (W[ROW_P, e] + drive.noise[i, m, NOISE_P]))
                W[ROW_MEAS + 2, e] = F + drive.noise[i, m, NOISE_F]
                L[LROW_SENSE, e] = m
                sensing = True
        if sensing:
            _estimate_lanes(i0, nb, W, L, oc, jo, jc, es)
    _store_lanes(i0, nb, ps, W)


@njit(cache=True, inline="always")
def _observe_lanes(i0, nb, sc, drive, jo, es, obs):
    """Observation rows of envs ``i0 .. i0 + nb - 1`` (see
    :mod:`mount_env.envs.observation`) into ``obs``, clipped."""
    k_act = es.a_prev.shape[1]
    for e in range(nb):
        i = i0 + e
        k = min(es.k_sim[i], drive.signals.shape[1] - 1)
        ph = drive.signals[i, k, SIG_PHASE]
        p_meas = sc.p_atm - es.meas[i, 1] / sc.A_a
        for r in range(4):
            obs[i, r] = es.z_hat[i, r] / sc.slug_scale[r]
        obs[i, OBS_X] = es.meas[i, 0] / sc.x_scale
        obs[i, OBS_F_T] = es.meas[i, 2] / es.F_ref[i]
        obs[i, OBS_P] = (p_meas - 0.5 * (sc.p_atm + sc.p_vac)) / (0.5 * (sc.p_atm - sc.p_vac))
        obs[i, OBS_SIN2] = math.sin(ph)
        obs[i, OBS_COS2] = math.cos(ph)
        obs[i, OBS_SIN4] = math.sin(2.0 * ph)
        obs[i, OBS_COS4] = math.cos(2.0 * ph)
        obs[i, OBS_F2] = drive.signals[i, k, SIG_F2] / sc.f2_scale
        for c in range(k_act):
            obs[i, OBS_ACTION + c] = es.a_prev[i, c]
    _joint_rows(i0, nb, jo, obs, OBS_ACTION + k_act)
    for e in range(nb):
        i = i0 + e
        for r in range(obs.shape[1]):
            v = obs[i, r]
            if not math.isfinite(v):
                v = 0.0 if math.isnan(v) else (sc.bound if v > 0 else -sc.bound)
            obs[i, r] = min(max(v, -sc.bound), sc.bound)


@njit(cache=True, inline="always")
def _score_lanes(i0, nb, actions, move, sc, es, out, L):
    """Reward and end flags of the steps of envs ``i0 .. i0 + nb - 1`` (see the env docs;
    ``L[LROW_DONE]`` their simulation samples); the action becomes the previous action. An
    env that did not move (``move`` False) has a zero row.

    The vibration term is the force less its running mean ``F_mean[i]`` (first-order,
    weight ``beta`` per simulation sample; 0 keeps the mean at 0): a valve held open on
    average shifts the static load, which is not vibration."""
    for e in range(nb):
        i = i0 + e
        if not move[i]:
            out.table[TAB_N_SUB, i] = 0
            out.table[TAB_REWARD, i] = 0.0
            out.table[TAB_TERMINATED, i] = 0.0
            out.table[TAB_TRUNCATED, i] = 0.0
            for j in range(out.F.shape[1]):
                out.F[i, j] = 0.0
            continue
        n = L[LROW_DONE, e]
        out.table[TAB_N_SUB, i] = n
        for j in range(n, out.F.shape[1]):
            out.F[i, j] = 0.0
        ms = 0.0
        m = es.F_mean[i]
        for j in range(n):
            d = out.F[i, j] - m
            ms += d * d
            m += sc.beta * d
        es.F_mean[i] = m
        ms /= max(n, 1)
        du2 = 0.0
        for c in range(es.a_prev.shape[1]):
            d = sc.du_scale * (actions[i, c] - es.a_prev[i, c])
            du2 += d * d
            es.a_prev[i, c] = actions[i, c]
        term = es.fault[i] != 0
        out.table[TAB_TERMINATED, i] = term
        out.table[TAB_TRUNCATED, i] = (es.k_sim[i] >= es.end[i]) and not term
        out.table[TAB_REWARD, i] = -sc.bound if term else -ms / (es.F_ref[i] * es.F_ref[i]) - sc.lam * du2


@njit(cache=True, inline="always")
def _report_lanes(i0, nb, ps, drive, jo, es, out):
    """The state rows of ``out.table`` for envs ``i0 .. i0 + nb - 1`` (see :data:`TABLE`),
    and the time and phase of the step's samples (``out.t``, ``out.phase``)."""
    T = drive.signals.shape[1] - 1
    for e in range(nb):
        i = i0 + e
        k = min(es.k_sim[i], T)
        n = int(out.table[TAB_N_SUB, i])
        for r in range(4):
            out.table[TAB_Z_TRUE + r, i] = ps.z[i, r]
            out.table[TAB_EKF_ERROR + r, i] = es.z_hat[i, r] - ps.z[i, r]
        out.table[TAB_VALVE, i] = ps.valve[i]
        out.table[TAB_P_A, i] = ps.p_a[i]
        out.table[TAB_U, i] = _mean_command(out.u, i, n)
        out.table[TAB_PHASE, i] = drive.signals[i, k, SIG_PHASE]
        out.table[TAB_F2, i] = drive.signals[i, k, SIG_F2]
        out.table[TAB_K_SIM, i] = es.k_sim[i]
        out.table[TAB_T, i] = drive.t[k]
        out.table[TAB_RESETS, i] = _joint_resets(i, jo)
        k0 = es.k_sim[i] - n  # the step's first sample (each sample taken moved k_sim on by one)
        for j in range(out.t.shape[1]):
            kj = min(k0 + 1 + j, T)
            out.t[i, j] = drive.t[kj]
            out.phase[i, j] = drive.signals[i, kj, SIG_PHASE]


@njit(cache=True, inline="always")
def _mean_command(u, i, n):
    """Mean of the step's ``n`` commands ``u[i]``: the command itself when it was held (no
    rounding of a sum), 0 for a step that did not move."""
    if n == 0:
        return 0.0
    held = True
    total = 0.0
    for j in range(n):
        held = held and u[i, j] == u[i, 0]
        total += u[i, j]
    return u[i, 0] if held else total / n


@njit(cache=True, error_model="numpy", _nrt=False)
def _step_block(i0, nb, actions, move, mm, ac, ps, drive, oc, jo, jc, es, sc, out):
    """One control step of envs ``i0 .. i0 + nb - 1`` (no motion where ``move[i]`` is
    False: an env the vector env is resetting, whose previous action and state stay).

    Not inlined into the parallel loop, whose transformations would then see the in-place
    updates through views of the bundles and reorder them (measured: the batched env then
    differed from the single one). ``error_model="numpy"``: see
    :func:`mount_env.actuator.chamber_solve_lanes` (no division of the step's own envs is
    by zero: the pressures stay within ``[p_vac, p_atm]``, ``F_ref`` is positive).
    ``_nrt=False``: no reference counting (see the kernel's notes above); nothing here may
    allocate or keep an array."""
    W, L = _scratch()
    _commands_lanes(i0, nb, actions, move, sc, drive, es, out.u, oc.multiple, L)
    _advance_lanes(i0, nb, out.u, out.F, 0, mm, ac, ps, drive, oc, jo, jc, es, W, L)
    _score_lanes(i0, nb, actions, move, sc, es, out, L)
    _observe_lanes(i0, nb, sc, drive, jo, es, out.obs)
    _report_lanes(i0, nb, ps, drive, jo, es, out)


@njit(cache=True, error_model="numpy")
def _step_serial(actions, move, mm, ac, ps, drive, oc, jo, jc, es, sc, out):
    """All envs on this thread, a block at a time: for small N the thread pool costs more
    than it saves."""
    n = actions.shape[0]
    for i0 in range(0, n, LANES):
        _step_block(i0, min(LANES, n - i0), actions, move, mm, ac, ps, drive, oc, jo, jc, es, sc, out)


@njit(cache=True, parallel=True, error_model="numpy")
def _step_parallel(actions, move, mm, ac, ps, drive, oc, jo, jc, es, sc, out):
    """:func:`_step_serial` on all cores, a block per task."""
    n = actions.shape[0]
    for b in prange((n + LANES - 1) // LANES):
        i0 = b * LANES
        _step_block(i0, min(LANES, n - i0), actions, move, mm, ac, ps, drive, oc, jo, jc, es, sc, out)


@njit(cache=True, error_model="numpy")
def _advance_held(i, u, n, mm, ac, ps, drive, oc, jo, jc, es, F_row, u_row):
    """Env ``i`` for ``n`` simulation steps with the command ``u`` held (pre-roll, reference)."""
    for j in range(n):
        u_row[j] = u
    W, L = _scratch()
    L[LROW_TODO, 0] = n
    _advance_lanes(i, 1, u_row.reshape((1, n)), F_row.reshape((1, n)), i, mm, ac, ps, drive, oc, jo, jc, es, W, L)


@njit(cache=True, error_model="numpy")
def _held_block(i0, nb, rows, u, n, mm, ac, ps, drive, oc, jo, jc, es, F_out):
    """:func:`_advance_held` for the envs of the block ``i0 .. i0 + nb - 1`` that have a row
    in ``F_out`` (``rows[i] >= 0``), in the block's lanes at once (each lane's numbers are
    the one env's, bit for bit: the step's lanes are); the others do not move. Not inlined
    into the parallel loop, for :func:`_step_block`'s reason."""
    W, L = _scratch()
    U, F = np.empty((LANES, n)), np.empty((LANES, n))
    for e in range(nb):
        L[LROW_TODO, e] = n if rows[i0 + e] >= 0 else 0
        for j in range(n):
            U[e, j] = u
    _advance_lanes(i0, nb, U, F, i0, mm, ac, ps, drive, oc, jo, jc, es, W, L)
    for e in range(nb):
        r = rows[i0 + e]
        if r >= 0:
            for j in range(n):
                F_out[r, j] = F[e, j]


@njit(cache=True, parallel=True, error_model="numpy")
def _held_parallel(blocks, rows, u, n, mm, ac, ps, drive, oc, jo, jc, es, F_out):
    """:func:`_held_block` for the blocks that start at ``blocks``, on all cores."""
    N = rows.shape[0]
    for b in prange(blocks.shape[0]):
        i0 = blocks[b]
        _held_block(i0, min(LANES, N - i0), rows, u, n, mm, ac, ps, drive, oc, jo, jc, es, F_out)


@njit(cache=True, error_model="numpy")
def _held_serial(blocks, rows, u, n, mm, ac, ps, drive, oc, jo, jc, es, F_out):
    N = rows.shape[0]
    for b in range(blocks.shape[0]):
        i0 = blocks[b]
        _held_block(i0, min(LANES, N - i0), rows, u, n, mm, ac, ps, drive, oc, jo, jc, es, F_out)


@njit(cache=True)
def _observe_all(sc, drive, jo, es, obs):
    _observe_lanes(0, obs.shape[0], sc, drive, jo, es, obs)


def compiled_entry(kernel: Any, args: tuple) -> Callable[..., None]:
    """The compiled machine-code entry of numba function ``kernel`` for the types of ``args``.

    Calling it skips numba's type dispatch, which costs tens of microseconds per call for
    named tuples (it types every field in Python) against 3 us for the step itself. Only
    for arguments of exactly these types: the driver passes the same arrays every step."""
    return kernel.compile(tuple(numba.typeof(a) for a in args))


# ---------------------------------------------------------------------------- driver


def _as_params(cls: type, src: Any) -> Any:
    """A parameter object as given, or loaded from its file or shipped name."""
    return src if isinstance(src, cls) else cls.from_yaml(src)


_EXPECTED = {
    "params": "a mount file or an identification result",
    "model": "a mount file, an identification result or a MountParams",
    "plant": "'model', 'identified', 'true', a mount file or a MountParams",
}


def _load_mount(src, argument: str) -> tuple[MountParams, dict, str]:
    """``(mount, sigma, where)`` of a mount file, an identification result or a MountParams;
    a file that does not load is refused naming the env's ``argument``."""
    if isinstance(src, MountParams):
        return src, {}, "a MountParams object"
    try:
        path = resolve_config(src, "mount")
        mount, sigma, _ = load_result(path)
    except ConfigError as e:
        raise ConfigError(
            f"HydroMount: argument {argument!r}: got {src!r}, expected {_EXPECTED[argument]} ({e})"
        ) from None
    return mount, sigma, str(path)


class Episode(NamedTuple):
    """What an episode plays instead of drawing it (:meth:`MountBatch.reset_one`): the
    scenario (an index of ``MountBatch.scenarios``), the plant's mount, its nonlinear aspects,
    its actuator unit (see :func:`mount_env.actuator.set_unit`); ``None``: as configured."""

    scenario: int | None = None
    plant: MountParams | None = None
    nonlinear: NonlinearParams | None = None
    actuator: ActuatorParams | None = None


class MountBatch:
    """N environments' plants, actuators, excitations and observers.

    Arguments:
        config: the validated :class:`EnvConfig`.
        n: number of environments.

    Each env's episode plays one of the config's scenarios (drawn per episode from the
    episode's random stream when there are several, or as :meth:`reset_one` is told); the
    buffers hold the longest, and each env's episode ends with its own scenario.
    """

    def __init__(self, config: EnvConfig, n: int):
        self.config = config
        self.n = n
        cfg = config
        self.model_mount, self.sigma, self.model_source = _load_mount(
            cfg.model if cfg.model is not None else cfg.params if cfg.params is not None else "identified",
            "model" if cfg.params is None else "params",
        )
        # The plant: the model itself, or another mount; the observer (and any model-based
        # controller) knows only the model, the mismatch being part of the problem.
        if cfg.plant == "model" or (cfg.plant == "identified" and cfg.params is not None):
            self.mount, self.plant_source = self.model_mount, "the model"
        elif cfg.plant == "true":
            self.mount = self.model_mount if cfg.params is not None else MountParams.from_yaml("nominal")
            self.plant_source = "the true mount"
        else:
            self.mount, _, self.plant_source = _load_mount(cfg.plant, "plant")
        self.actuator = _as_params(ActuatorParams, cfg.actuator)
        nl_src = cfg.nonlinear if cfg.nonlinear is not None else ("true" if cfg.plant == "true" else "off")
        self.nonlinear = _as_params(NonlinearParams, nl_src)
        # what randomize_nonlinear scales: the env's aspects, or the "true" plant's where they are off
        self._nonlinear_base = (self.nonlinear if self.nonlinear.active or cfg.randomize_nonlinear <= 0.0
                                else _as_params(NonlinearParams, "true"))
        if cfg.randomize == "sigma" and not self.sigma:
            raise ConfigError(
                f"HydroMount: argument 'randomize': 'sigma' needs a model with a sigma: section (an "
                f"identification result); {self.model_source} has none"
            )
        if cfg.randomize == "sigma":
            widest = max(s / getattr(self.mount, k) for k, s in self.sigma.items())
            if cfg.randomize_scale * widest > SIGMA_SPREAD_MAX:  # exp(N(0, s)) would reach e^(+-5 s) and beyond
                raise ConfigError(
                    f"HydroMount: argument 'randomize_scale': got {cfg.randomize_scale!r}, expected randomize_scale "
                    f"x the widest relative sigma ({widest:.3g}) at most {SIGMA_SPREAD_MAX:g} (a log-normal spread "
                    "of more than a factor e per sigma is no longer a scatter about the model)"
                )
        self.dt_ctrl = 1.0 / cfg.control_rate
        self.multiple = cfg.sim_multiple
        self.dt_sim = self.dt_ctrl / self.multiple
        self.n_pre_ctrl = int(round(PREROLL * cfg.control_rate))
        #: the scenarios episodes play: ``(name, ScenarioParams)``; :meth:`reset_one` may add one
        self.scenarios: list[tuple[str, Any]] = list(cfg.loaded_scenarios)
        #: simulation samples of an episode of each scenario, pre-roll included
        self.ends = [self._samples(sc, nm) for nm, sc in self.scenarios]
        self.T = max(self.ends)  # the buffers' length: the longest episode
        self.act = ActuatorConsts.of(self.actuator, self.dt_sim)
        #: the joint observer's model (the model's known constants, its unknowns as the
        #: scales), None with the states observer; :attr:`joint` holds the rest
        self.joint_consts = JointModel.of(self.model_mount).consts if cfg.observer == "joint" else None
        self.observer = self._checked_observer()
        self._alloc()
        #: each env's scenario (an index of :attr:`scenarios`)
        self.current = np.zeros(n, dtype=np.int64)
        self._cycle_room()
        #: passive RMS force of each scenario (the reward's and the observation's scale)
        self.F_refs: list[float] = []
        with np.errstate(all="ignore"):  # a mount that overflows shows as a non-finite reference, refused
            for j in range(len(self.scenarios)):
                self.F_refs.append(self._reference_rms(j))
        self.state.F_ref[:] = self.F_refs[0]

    def _samples(self, scenario: Any, label: str) -> int:
        """Simulation samples of an episode of ``scenario``, pre-roll included (checked)."""
        cfg = self.config
        per_env = (scenario.duration + PREROLL) * cfg.control_rate * cfg.sim_multiple
        check_samples("HydroMount", f"scenario {label!r} ({scenario.duration:g} s) at "
                      f"control_rate {cfg.control_rate:g} Hz x sim_multiple {cfg.sim_multiple}", per_env)
        check_samples("HydroMount", f"argument 'num_envs': {self.n} envs of {per_env:.3g} samples", self.n * per_env,
                      MAX_BATCH_SAMPLES)
        steps = int(round(scenario.duration * cfg.control_rate))
        if steps < 2:
            raise ConfigError(f"HydroMount: argument 'control_rate': got {cfg.control_rate!r}, {steps} control "
                              f"step(s) in scenario {label!r} ({scenario.duration:g} s); expected at least 2")
        f4 = 2.0 * scenario.highest_rpm / RPM_PER_HZ  # the highest engine order the env simulates
        if f4 >= 0.5 * cfg.control_rate * cfg.sim_multiple:
            raise ConfigError(f"HydroMount: scenario {label!r}: its 4th engine order reaches {f4:.4g} Hz (at "
                              f"{scenario.highest_rpm:.4g} rpm), at or above half the simulation rate (control_rate "
                              f"{cfg.control_rate:g} Hz x sim_multiple {cfg.sim_multiple} / 2), which cannot resolve "
                              f"it; expected below {0.25 * RPM_PER_HZ * cfg.control_rate * cfg.sim_multiple:.4g} rpm")
        return (self.n_pre_ctrl + steps) * self.multiple

    @property
    def scenario_name(self) -> str:
        """Env 0's scenario's name (of its current episode)."""
        return self.scenarios[int(self.current[0])][0]

    @property
    def scenario(self) -> Any:
        """Env 0's scenario (of its current episode), a ScenarioParams."""
        return self.scenarios[int(self.current[0])][1]

    @property
    def F_ref(self) -> float:
        """Env 0's episode's passive RMS force [N]."""
        return float(self.state.F_ref[0])

    def n_ctrl_of(self, i: int) -> int:
        """Control steps of env ``i``'s episode."""
        return int(self.state.end[i]) // self.multiple - self.n_pre_ctrl

    @property
    def n_ctrl(self) -> int:
        """Control steps of env 0's episode."""
        return self.n_ctrl_of(0)

    def _noise(self) -> tuple[float, np.ndarray, np.ndarray]:
        """The observers' measurement noise ``R`` [N^2], slug-state process noise (4, 4) and
        initial slug-state covariance (4, 4) (the same for both observers)."""
        cfg, model = self.config, self.model_mount
        R = max(cfg.sensor_sigma_F**2 + ((model.k_r + model.k_p) * cfg.sensor_sigma_x) ** 2, 1e-6)
        b_v = np.array([model.A_1 / model.m_1, model.A_2 / model.m_2])
        q = (b_v * model.k_p / model.A_p * max(cfg.sensor_sigma_x, 1e-8) * self.dt_ctrl) ** 2
        return R, np.diag([0.0, q[0], 0.0, q[1]]), np.diag((SLUG_SCALE * 0.5) ** 2)

    def _checked_observer(self) -> ObserverConsts:
        """The observer, refused if the model's parameters overflow its design (a ConfigError,
        not an OverflowError from its noise levels or a non-finite gain)."""
        try:
            with np.errstate(all="ignore"):
                obs = self._observer()
            fine = all(np.all(np.isfinite(a)) for a in (obs.Fz, obs.Gz, obs.HH, obs.K))
        except (OverflowError, ZeroDivisionError, ValueError, np.linalg.LinAlgError):
            fine = False
        if not fine:
            raise ConfigError(f"HydroMount: argument 'model': the parameters of {self.model_source} overflow the "
                              "observer's design; expected a mount of physical size")
        return obs

    def _observer(self) -> ObserverConsts:
        """The observer of the model (never the plant): its map, noise and gains."""
        Fz, Gz, HH = observer_matrices(JointModel.of(self.model_mount).consts, self.dt_ctrl)
        R, Q4, P0_slug = self._noise()
        # Every env's observer starts from the same covariance, and its recursion does not
        # depend on the data: the gains of all its updates are computed once, here.
        K, _ = observer_gains(Fz, Gz, HH, Q4, R, P0_slug, self.T // self.multiple + 1)
        return ObserverConsts(Fz, Gz, HH, K, self.multiple)

    def _joint_observer(self) -> JointObserver | None:
        """The joint observer's per-env arrays and constants (None with the states observer):
        the states observer's noise, and :data:`JOINT_PRIOR_SIGMA`, :data:`JOINT_WALK` on the
        log-parameters."""
        if self.config.observer != "joint":
            return None
        n, n_par = self.n, N_STATE - N_SLUG
        R, Q4, P0_slug = self._noise()
        Q = np.zeros((N_STATE, N_STATE))
        Q[:N_SLUG, :N_SLUG] = Q4
        Q[N_SLUG:, N_SLUG:] = np.eye(n_par) * JOINT_WALK**2 * self.dt_ctrl
        P0 = np.zeros((N_STATE, N_STATE))
        P0[:N_SLUG, :N_SLUG] = P0_slug
        P0[N_SLUG:, N_SLUG:] = np.eye(n_par) * JOINT_PRIOR_SIGMA**2
        return JointObserver(np.zeros((n, N_STATE)), np.zeros((n, N_STATE, N_STATE)),
                             np.zeros((n, JOINT_WORK_ROWS, N_STATE)), np.zeros(n, dtype=np.int64),
                             Q, P0, float(R), self.dt_ctrl, JOINT_RUNAWAY)

    # ------------------------------------------------------------------ storage

    def _alloc(self) -> None:
        n, T, cfg = self.n, self.T, self.config
        M = T // self.multiple
        self.drive = Drive(np.zeros((n, T + 1, 3)), np.zeros((n, M + 1, 3)), self._times(T))
        self.matrices = MountMatrices.zeros(n)
        self.plant = PlantState.zeros(n, self.act)
        k = action_size(cfg.action_type)
        self.state = EnvState(
            np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64), np.zeros((n, 4)), np.zeros((n, 3)),
            np.zeros(n), np.zeros((n, k)), np.full(n, T, dtype=np.int64), np.ones(n),
        )
        #: the joint observer's state and constants (None with the states observer)
        self.joint = self._joint_observer()
        a = self.actuator
        self.score = ScoreConsts(
            ACTION_KINDS[cfg.action_type], 1.0 if cfg.action_type == "onoff" else 0.5, float(cfg.reward_lambda),
            -math.expm1(-self.dt_sim / cfg.reward_tau) if cfg.reward_tau > 0 else 0.0,
            a.p_atm, a.p_vac, a.A_a, SLUG_SCALE.copy(), X_SCALE, F2_SCALE, OBS_BOUND,
        )
        self._out_width(self.multiple)
        self._move = np.ones(n, dtype=np.bool_)
        #: whether the batch's compiled work runs on all cores (numba's thread pool: not for
        #: small batches, whose processes may fork, as SubprocVecEnv's do)
        self._parallel = n >= PARALLEL_MIN_ENVS
        self._kernel = self._step_args = None
        #: the step's actions (N, k), as validated; :meth:`run_step` reads them
        self.actions = np.zeros((n, k))
        self.drawn: list[dict] = [{} for _ in range(n)]
        self.rpm = np.zeros(n)

    def _times(self, T: int) -> np.ndarray:
        """The time [s] of each of ``T + 1`` simulation samples (t = 0 after the pre-roll)."""
        return (np.arange(T + 1) - self.n_pre_ctrl * self.multiple) * self.dt_sim

    @property
    def t_sim(self) -> np.ndarray:
        """Time [s] of every simulation sample of the longest episode (t = 0 after the pre-roll)."""
        return self.drive.t

    def _grow(self, T: int) -> None:
        """Room for episodes of ``T`` simulation samples; every env's state is kept."""
        M = T // self.multiple
        pad = T - self.T
        d = self.drive
        self.drive = Drive(np.pad(d.signals, ((0, 0), (0, pad), (0, 0)), mode="edge"),
                           np.pad(d.noise, ((0, 0), (0, M - self.T // self.multiple), (0, 0))), self._times(T))
        self.T = T
        self.observer = self._observer()
        self._kernel = None

    def _out_width(self, width: int) -> None:
        """(Re)allocate the step's output buffers for ``width`` simulation samples per step."""
        n = self.n
        self.out = StepOut(
            np.zeros((n, width)), np.zeros((n, width)), np.zeros((n, width)), np.zeros((n, width)),
            np.zeros((n, self.obs_dim), dtype=np.float32), np.zeros((TAB_WIDTH, n)),
        )

    @property
    def obs_dim(self) -> int:
        """Length of an observation row (action type and observer)."""
        return obs_dim(self.config.action_type, self.config.observer)

    def _args(self) -> tuple:
        return self.matrices, self.act, self.plant, self.drive, self.observer, self.joint, self.joint_consts, self.state

    def scenario_index(self, name: str, params: Any) -> int:
        """The index of scenario ``params`` (called ``name``; as :func:`load_scenario` gives
        them) in :attr:`scenarios`, added (buffers grown, its reference force measured) if it
        is new."""
        for j, (_, sc) in enumerate(self.scenarios):
            if sc == params:
                return j
        end = self._samples(params, name)
        # its reference force, as the env would measure it: on a batch of its own, since
        # every env here may be mid-episode
        F_ref = MountBatch(dataclasses.replace(self.config, scenario=params), 1).F_ref
        if end > self.T:
            self._grow(end)
        self.scenarios.append((name, params))
        self.ends.append(end)
        self.F_refs.append(F_ref)
        self._cycle_room()
        return len(self.scenarios) - 1

    def _cycle_room(self) -> None:
        """The cycle type's step is one engine period: room for the longest any episode of the
        scenarios can have, so that a step's outputs have one length all along (Gymnasium's
        vector envs stack them)."""
        if self.config.action_type != "cycle":
            return
        lowest = max(min(sc.lowest_rpm for _, sc in self.scenarios), 1.0)  # rpm
        width = min(int(math.ceil(30.0 / lowest / self.dt_sim)) + 2, self.T + 2)
        if width > self.out.F.shape[1]:
            self._out_width(width)
            self._kernel = None

    def _draw_mount(self, rng: np.random.Generator, randomize: bool) -> tuple[MountParams, dict]:
        cfg = self.config
        if cfg.randomize is None or not randomize:
            return self.mount, {}
        if cfg.randomize == "sigma":
            drawn = {}
            for k, s in self.sigma.items():
                v = getattr(self.mount, k)
                rel = cfg.randomize_scale * s / v
                drawn[k] = float(v * math.exp(rng.normal(0.0, rel)))  # log-normal: stays positive
        else:
            drawn = {
                k: float(getattr(self.mount, k) * (1.0 + cfg.randomize_scale * h * rng.uniform(-1.0, 1.0)))
                for k, h in sorted(cfg.randomize_ranges.items())
            }
        return self.mount.replace(**drawn), drawn

    def _draw_nonlinear(self, rng: np.random.Generator, randomize: bool) -> tuple[NonlinearParams, dict]:
        f = self.config.randomize_nonlinear
        if f <= 0.0 or not randomize:
            return self.nonlinear, {}
        base = self._nonlinear_base
        span = math.log(f)
        drawn = {k: float(getattr(base, k) * math.exp(rng.uniform(-span, span))) for k in ("c_q1", "c_q2", "beta")}
        return base.replace(orifice_turbulence=True, rubber_stiffening=True, **drawn), drawn

    def _draw_actuator(self, rng: np.random.Generator, randomize: bool) -> tuple[ActuatorParams, dict]:
        h = self.config.randomize_actuator
        if h <= 0.0 or not randomize:
            return self.actuator, {}
        drawn = {k: float(getattr(self.actuator, k) * (1.0 + h * rng.uniform(-1.0, 1.0))) for k in UNIT_FIELDS}
        return self.actuator.replace(**drawn), drawn

    # ------------------------------------------------------------------ episodes

    def reset_one(self, i: int, rng: np.random.Generator, randomize: bool = True, preroll: float | None = None,
                  episode: Episode | None = None) -> None:
        """Start a new episode for env ``i``; all its randomness comes from ``rng``.
        ``preroll`` overrides the config's pre-roll command (the passive reference uses 0);
        ``episode`` fixes what the episode would otherwise draw (its scenario, plant,
        nonlinear aspects, actuator unit), or leaves it to the config (a ``None`` field)."""
        self.reset_many([i], [rng], randomize, preroll, [episode])

    def reset_many(self, envs: Sequence[int], rngs: Sequence[np.random.Generator], randomize: bool = True,
                   preroll: float | None = None, episodes: Sequence[Episode | None] | None = None) -> None:
        """:meth:`reset_one` for each env of ``envs`` (distinct), from its own generator of
        ``rngs`` (and episode of ``episodes``): the same numbers as one at a time, with the
        excitations and the pre-rolls run together (the pre-rolls a block of envs in SIMD
        lanes), on all cores in a batch of :data:`PARALLEL_MIN_ENVS` envs or more."""
        idx = self._checked_resets(envs, rngs, episodes)
        if idx.size == 0:
            return
        groups: dict[int, list[tuple[int, EngineDraw]]] = {}  # scenario -> its episodes' envs and draws
        for r, i in enumerate(idx):
            j, engine = self._start_episode(int(i), rngs[r], randomize, None if episodes is None else episodes[r])
            groups.setdefault(j, []).append((int(i), engine))
        d, st, a = self.drive, self.state, self.actuator
        for j, items in groups.items():  # the excitations, a scenario's episodes together
            rows = np.array([i for i, _ in items], dtype=np.int64)
            realise_into(self.scenarios[j][1], self.t_sim, [e for _, e in items], rows,
                         d.signals[:, :, SIG_X], d.signals[:, :, SIG_PHASE], d.signals[:, :, SIG_F2], self._parallel)
            for i, engine in items:
                self.rpm[i] = engine.rpm
                fa0 = a.A_a * (a.p_atm - (a.p_atm + d.noise[i, 0, NOISE_P]))
                st.meas[i] = [d.signals[i, 0, SIG_X] + d.noise[i, 0, NOISE_X], fa0, 0.0]
        # Pre-roll with the valve held (at rest by default): the episode starts in steady
        # state, and the reward's running mean starts at the pre-roll's mean force.
        n_pre = self.n_pre_ctrl * self.multiple
        u = self.config.preroll_command if preroll is None else preroll
        F_pre = self._advance_held_many(idx, float(u), n_pre)
        for r, i in enumerate(idx):
            self.state.F_mean[i] = self._preroll_mean(int(i), F_pre[r])

    def _checked_resets(self, envs: Any, rngs: Sequence[Any], episodes: Sequence[Any] | None) -> np.ndarray:
        """:meth:`reset_many`'s arguments checked before any env is touched (a ValueError or
        ConfigError naming what is wrong); the envs as int64 indices."""
        idx = np.asarray(envs).reshape(-1)
        if idx.size and idx.dtype.kind not in "iu":  # (a bool mask or floats would pick other envs)
            raise ValueError(f"reset_many: argument 'envs': got {idx.dtype} values, expected integer indices")
        idx = idx.astype(np.int64)
        if len(rngs) != idx.size or (episodes is not None and len(episodes) != idx.size):
            raise ValueError(f"reset_many: {idx.size} envs, {len(rngs)} generators and "
                             f"{'no' if episodes is None else len(episodes)} episodes; expected one of each per env")
        if idx.size and (np.unique(idx).size != idx.size or idx.min() < 0 or idx.max() >= self.n):
            raise ValueError(f"reset_many: envs must be distinct indices in [0, {self.n}), got {idx.tolist()}")
        for r, rng in enumerate(rngs):
            if not isinstance(rng, np.random.Generator):
                raise ValueError(f"reset_many: generator {r}: got {type(rng).__name__}, expected a "
                                 "numpy.random.Generator")
        for r, ep in enumerate(episodes or ()):
            if ep is None:
                continue
            if not isinstance(ep, Episode):
                raise ValueError(f"reset_many: episode {r}: got {type(ep).__name__}, expected an Episode or None")
            if ep.scenario is not None and not (isinstance(ep.scenario, (int, np.integer)) and not isinstance(
                    ep.scenario, bool) and 0 <= ep.scenario < len(self.scenarios)):
                raise ValueError(f"reset_many: episode {r}: scenario {ep.scenario!r}, expected an index in "
                                 f"[0, {len(self.scenarios)})")
            for field, cls in (("plant", MountParams), ("nonlinear", NonlinearParams), ("actuator", ActuatorParams)):
                v = getattr(ep, field)
                if v is not None and not isinstance(v, cls):
                    raise ValueError(f"reset_many: episode {r}: {field}: got {type(v).__name__}, expected "
                                     f"{cls.__name__} or None")
            if ep.actuator is not None and ep.actuator is not self.actuator:
                check_unit(ep.actuator, self.actuator)
        return idx

    def _start_episode(self, i: int, rng: np.random.Generator, randomize: bool,
                       episode: Episode | None) -> tuple[int, EngineDraw]:
        """Env ``i``'s episode drawn from ``rng`` and its state at rest, but for its
        excitation (returned: its scenario and draw, for :meth:`reset_many` to realise) and
        what reads it, and the pre-roll."""
        cfg = self.config
        ep = episode or Episode()
        if ep.scenario is not None:
            j = ep.scenario
        elif len(self.scenarios) > 1 and len(cfg.scenarios) > 1:
            j = int(rng.integers(len(cfg.scenarios)))  # the config's own, in its order
        else:
            j = 0
        self.current[i] = j
        mount, drawn = (ep.plant, {}) if ep.plant is not None else self._draw_mount(rng, randomize)
        nonlinear, d_nl = (ep.nonlinear, {}) if ep.nonlinear is not None else self._draw_nonlinear(rng, randomize)
        unit, d_act = (ep.actuator, {}) if ep.actuator is not None else self._draw_actuator(rng, randomize)
        self.drawn[i] = {**drawn, **d_nl, **d_act}
        self.matrices.set(i, mount, nonlinear, self.dt_sim)
        set_unit(self.plant, i, self.act, unit, self.actuator)
        st = self.state
        st.end[i] = self.ends[j]
        if j < len(self.F_refs):  # (not while the reference itself is measured)
            st.F_ref[i] = self.F_refs[j]
        engine = draw(self.scenarios[j][1], rng)
        M = self.T // self.multiple
        noise = self.drive.noise
        for col, sigma in ((NOISE_X, cfg.sensor_sigma_x), (NOISE_F, cfg.sensor_sigma_F), (NOISE_P, cfg.sensor_sigma_p)):
            noise[i, :, col] = rng.normal(0.0, sigma, M + 1)
        st.k_sim[i] = 0
        self.plant.reset(i, self.actuator.p_atm)
        st.z_hat[i] = 0.0
        if self.joint is not None:  # the model's parameters, with the prior spread
            self.joint.xi[i] = 0.0
            self.joint.P[i] = self.joint.P0
            self.joint.resets[i] = 0
        st.fault[i] = 0
        st.F_mean[i] = 0.0
        st.a_prev[i] = self.neutral_action()
        return j, engine

    def _advance_held_many(self, idx: np.ndarray, u: float, n: int) -> np.ndarray:
        """:meth:`advance_held` for the envs ``idx`` at once; ``F_T`` [N] (len(idx), n)."""
        F = np.zeros((idx.size, n))
        rows = np.full(self.n, -1, dtype=np.int64)
        rows[idx] = np.arange(idx.size)
        blocks = np.unique(idx // LANES) * LANES
        kernel = _held_parallel if self._parallel and blocks.size > 1 else _held_serial
        kernel(blocks, rows, u, n, *self._args(), F)
        return F

    def advance_held(self, i: int, u: float, n: int) -> np.ndarray:
        """Advance env ``i`` by ``n`` simulation steps with the valve command ``u`` held;
        returns ``F_T`` [N] of each step (n,)."""
        F, u_row = np.zeros(n), np.zeros(n)
        _advance_held(i, float(u), n, *self._args(), F, u_row)
        return F

    def _preroll_mean(self, i: int, F_pre: np.ndarray) -> float:
        """Mean force over the whole engine cycles (2nd order) of the pre-roll's second half
        (over that half if it holds none): a part cycle would bias it by up to A / (pi n)."""
        n = F_pre.size
        if n < 2:
            return 0.0
        cyc = np.floor(self.drive.phase[i, 1 : n + 1] / (2 * np.pi))
        h = n // 2
        keep = (cyc > cyc[h]) & (cyc < cyc[-1])
        return float(F_pre[keep].mean()) if keep.any() else float(F_pre[h:].mean())

    # ------------------------------------------------------------------ reference

    def _reference_rms(self, j: int) -> float:
        """RMS of the passive mount's dynamic F_T over one reference episode (seed 0) of
        scenario ``j`` (env 0 plays it: call before env 0's episode, or keep and restore it)."""
        self.reset_one(0, np.random.default_rng(0), randomize=False, preroll=0.0, episode=Episode(scenario=j))
        F = self.advance_held(0, 0.0, int(self.state.end[0]) - self.n_pre_ctrl * self.multiple)
        F = F - F.mean()
        rms = float(np.sqrt(np.mean(F**2)))
        if not math.isfinite(rms):
            raise ConfigError(f"HydroMount: the plant ({self.plant_source}) and scenario {self.scenarios[j][0]!r} "
                              f"overflow the simulation (the passive reference force is {rms!r}); expected the "
                              "mount's and the scenario's magnitudes of physical size")
        if not rms > 0:
            raise ConfigError(f"HydroMount: the plant ({self.plant_source}) on scenario {self.scenarios[j][0]!r} gives "
                              "no transmitted force to score; expected a mount of physical size")
        return rms

    # ------------------------------------------------------------------ control steps

    def neutral_action(self) -> np.ndarray:
        """The pre-roll's valve as the observation's previous-action rows see it: ``2 u - 1``
        (-1 at rest) for the continuous and cycle types, 0 for on/off."""
        kind = self.config.action_type
        if kind == "onoff":
            return np.zeros(1)
        return np.full(action_size(kind), 2.0 * self.config.preroll_command - 1.0)

    def observe(self) -> np.ndarray:
        """Observation rows (N, obs_dim), float32, clipped to +/- OBS_BOUND; see the env docs."""
        obs = np.empty((self.n, self.obs_dim), dtype=np.float32)
        _observe_all(self.score, self.drive, self.joint, self.state, obs)
        return obs

    def step(self, actions: np.ndarray, move: np.ndarray | None = None, fresh: bool = False) -> StepOut:
        """One control step of all N envs with validated ``actions`` (N, k); envs where
        ``move`` is False stay as they are (their row of the output says so: ``n_sub = 0``).

        Returns the output bundle. With ``fresh``, its arrays are new ones that no later step
        writes, to be handed out as they are: the step writes every number of them but ``u``
        past each env's ``n_sub`` (never read: the mean command reads the first ``n_sub``);
        else the next step reuses them (copy what you keep).
        """
        if fresh:
            self.out = StepOut(*(np.empty_like(a) for a in self.out))
            if self._step_args is not None:
                self._step_args = (*self._step_args[:-1], self.out)
        self.actions[:] = actions
        if move is not None:
            self._move[:] = move
        self.run_step()
        if move is not None:
            self._move[:] = True
        return self.out

    def run_step(self) -> None:
        """:meth:`step` with the actions already in ``self.actions`` (the single env's path)."""
        if self._kernel is None:
            self._step_args = (self.actions, self._move, *self._args(), self.score, self.out)
            self._kernel = compiled_entry(_step_parallel if self._parallel else _step_serial,
                                          self._step_args)
        self._kernel(*self._step_args)

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state["_kernel"] = state["_step_args"] = None  # machine code does not pickle; found again
        return state

