"""The environments' engine room: N mounts with actuators and observers, stepped together.

Both the single environment (:class:`~mount_env.envs.hydromount.HydroMountEnv`, N = 1) and
the batched one (:class:`~mount_env.envs.vector.HydroMountVectorEnv`) drive a
:class:`MountBatch`; the physics of a step is one compiled kernel, :func:`_advance`, so the
two cannot drift apart.

Per simulation step (``dt_sim = 1 / (control_rate * sim_multiple)``) the kernel advances,
for every env: the valve (exact first-order lag), the chamber pressure (backward Euler,
:mod:`mount_env.actuator`), the mount (exact first-order-hold discretisation with the air
force at both ends of the step, :mod:`mount_env.plant`), the turbulent orifice loss (held
over the step) and the rubber stiffening (in ``F_T``). Every ``sim_multiple`` steps the
sensors are sampled (``x``, ``F_T``, ``p_a`` with Gaussian noise drawn at reset) and the
observer takes one step (:func:`mount_env.estimation.ekf.gain_observer_step`: the joint EKF
with the identified parameters held, its RK4 step precomputed as the linear map it is, and
its gains, which do not depend on the data, computed once for all envs).
The envs are independent, so the kernel runs them on all cores (numba ``prange``).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import njit, prange

from ..actuator import _chamber_step_scalar, _consts
from ..errors import ConfigError
from ..estimation.ekf import JointModel, gain_observer_step, observer_gains, observer_matrices
from ..estimation.result import load_result
from ..model import LinearMount
from ..params import ActuatorParams, MountParams, NonlinearParams, resolve_config
from ..plant import Discretisation
from ..scenarios import load_scenario, realise
from .config import EnvConfig

__all__ = ["EnvConfig", "MountBatch", "FAULTS", "OBS_F_T", "OBS_SIN2", "OBS_COS2", "OBS_F2", "OBS_ACTION", "F2_SCALE"]

#: Reasons a step can end an episode with ``terminated=True``.
FAULTS = {1: "non-finite plant state", 2: "observer diverged"}
_PREROLL = 0.2  # s simulated before t = 0 so that episodes start in steady state
_X_SCALE = 1e-4  # m, engine-side amplitude scale of the observation
_SLUG_SCALE = np.array([1e-3, 0.1, 1e-3, 0.1])  # m, m/s: slug-state scale of the observation
F2_SCALE = 100.0  # Hz, scale of the observation's engine-order frequency
#: Rows of the observation (HydroMountEnv's table): 0-3 slug-state estimate, then these.
OBS_X, OBS_F_T, OBS_P = 4, 5, 6
OBS_SIN2, OBS_COS2, OBS_SIN4, OBS_COS4 = 7, 8, 9, 10  # sin/cos of the 2nd- and 4th-order phase
OBS_F2 = 11  # 2nd-order frequency / F2_SCALE
OBS_ACTION = 12  # previous action (one row per action component)
OBS_BOUND = 100.0  # observations are clipped to [-OBS_BOUND, OBS_BOUND]


@njit(cache=True)
def _advance_env(
    i, slab,
    n_sub, u_sub,  # (N,), (N, S): substeps this call and the valve command of each
    k_sim, z, p_a, s_v,  # (N,), (N, 4), (N,), (N,): plant state, updated in place
    X, NX, NF, NP,  # (N, T+1) excitation; (N, M+1) sensor noise of x, F_T, p_a
    Phi, G0, G1, Gw, Cv, Dv, cq, krb,  # per-env mount: (N,4,4) (N,4,2)x3 (N,4) (N,2) (N,2) (N,)
    act, alpha, A_a, p_atm, dt_sim, atol,  # actuator constants
    multiple, zh, meas, Fz, Gz, HH, Kseq,  # observer: (N,4) (N,3), its model, gains (M+1, 4)
    F_out, fault,  # (N, S) F_T at each substep; (N,) fault code, 0 = none
):
    """Advance env ``i`` by ``n_sub[i]`` simulation steps (see the module docstring).

    ``slab`` (4, k) is scratch space of the calling thread (no allocation per env)."""
    if fault[i] != 0:
        return
    zn = slab[:, 0]
    for j in range(n_sub[i]):
        k = k_sim[i]
        u = min(max(u_sub[i, j], 0.0), 1.0)
        s_new = s_v[i] + (u - s_v[i]) * alpha
        p_new = _chamber_step_scalar(p_a[i], s_new, dt_sim, act, atol, 50)
        f0 = A_a * (p_atm - p_a[i])
        f1 = A_a * (p_atm - p_new)
        x0 = X[i, k]
        x1 = X[i, k + 1]
        w0 = -cq[i, 0] * abs(z[i, 1]) * z[i, 1]
        w1 = -cq[i, 1] * abs(z[i, 3]) * z[i, 3]
        for r in range(4):
            v = G0[i, r, 0] * x0 + G0[i, r, 1] * f0 + G1[i, r, 0] * x1 + G1[i, r, 1] * f1
            v += Gw[i, r, 0] * w0 + Gw[i, r, 1] * w1
            for c in range(4):
                v += Phi[i, r, c] * z[i, c]
            zn[r] = v
        F = Dv[i, 0] * x1 + Dv[i, 1] * f1 + krb[i] * x1 * x1 * x1
        for r in range(4):
            z[i, r] = zn[r]
            F += Cv[i, r] * zn[r]
        s_v[i] = s_new
        p_a[i] = p_new
        F_out[i, j] = F
        k_sim[i] = k + 1
        if not (math.isfinite(F) and math.isfinite(p_new)):
            fault[i] = 1
            break
        if (k + 1) % multiple == 0:
            m = (k + 1) // multiple
            x_m = x1 + NX[i, m]
            F_m = F + NF[i, m]
            p_m = p_new + NP[i, m]
            fa_m = A_a * (p_atm - p_m)
            innov = gain_observer_step(zh[i], meas[i, 0], x_m, meas[i, 1], fa_m, F_m, Fz, Gz, HH, Kseq[m - 1])
            meas[i, 0] = x_m
            meas[i, 1] = fa_m
            meas[i, 2] = F_m
            ok = math.isfinite(innov)
            for r in range(4):
                ok = ok and math.isfinite(zh[i, r])
            if not ok:
                fault[i] = 2
                break


@njit(cache=True)
def _advance_serial(
    n_sub, u_sub, k_sim, z, p_a, s_v, X, NX, NF, NP, Phi, G0, G1, Gw, Cv, Dv, cq, krb,
    act, alpha, A_a, p_atm, dt_sim, atol, multiple, zh, meas, Fz, Gz, HH, Kseq, F_out, fault, work,
):
    """All N envs on this thread: for small N the thread pool costs more than it saves."""
    for i in range(z.shape[0]):
        _advance_env(
            i, work[0], n_sub, u_sub, k_sim, z, p_a, s_v, X, NX, NF, NP, Phi, G0, G1, Gw, Cv, Dv, cq, krb, act, alpha, A_a, p_atm, dt_sim, atol, multiple, zh, meas, Fz, Gz, HH, Kseq, F_out, fault,
        )


#: Batches at least this large run on all cores.
PARALLEL_MIN_ENVS = 64


@njit(cache=True)
def _post_env(
    i, F_out, n_sub, a_vec, a_prev, du_scale, lam, F_ref, F_mean, beta,
    fault, k_sim, T, zh, meas, phase, f2, p_atm, p_vac, A_a, slug_scale, x_scale, f2_scale, bound,
    obs, reward, terminated, truncated,
):
    """Reward, end flags and observation row of env ``i`` after a step (see the env docs).

    The vibration term is the force less its running mean ``F_mean[i]`` (first-order, weight
    ``beta`` per simulation sample; 0 keeps the mean at 0): a valve held open on average
    shifts the static load, which is not vibration (DESIGN.md Sec. 7 removes the mean too).
    """
    na = a_vec.shape[1]
    ms = 0.0
    m = F_mean[i]
    for j in range(n_sub[i]):
        e = F_out[i, j] - m
        ms += e * e
        m += beta * e
    F_mean[i] = m
    ms /= max(n_sub[i], 1)
    du2 = 0.0
    for c in range(na):
        d = du_scale * (a_vec[i, c] - a_prev[i, c])
        du2 += d * d
    terminated[i] = fault[i] != 0
    truncated[i] = (k_sim[i] >= T) and not terminated[i]
    reward[i] = -bound if terminated[i] else -ms / (F_ref * F_ref) - lam * du2
    k = min(k_sim[i], phase.shape[1] - 1)
    p_meas = p_atm - meas[i, 1] / A_a
    row = obs[i]
    for r in range(4):
        row[r] = zh[i, r] / slug_scale[r]
    row[OBS_X] = meas[i, 0] / x_scale
    row[OBS_F_T] = meas[i, 2] / F_ref
    row[OBS_P] = (p_meas - 0.5 * (p_atm + p_vac)) / (0.5 * (p_atm - p_vac))
    row[OBS_SIN2] = math.sin(phase[i, k])
    row[OBS_COS2] = math.cos(phase[i, k])
    row[OBS_SIN4] = math.sin(2.0 * phase[i, k])
    row[OBS_COS4] = math.cos(2.0 * phase[i, k])
    row[OBS_F2] = f2[i, k] / f2_scale
    for c in range(na):
        row[OBS_ACTION + c] = a_vec[i, c]
    for r in range(row.size):
        v = row[r]
        if not math.isfinite(v):
            v = 0.0 if math.isnan(v) else (bound if v > 0 else -bound)
        row[r] = min(max(v, -bound), bound)


@njit(cache=True)
def _post_serial(
    F_out, n_sub, a_vec, a_prev, du_scale, lam, F_ref, F_mean, beta,
    fault, k_sim, T, zh, meas, phase, f2, p_atm, p_vac, A_a, slug_scale, x_scale, f2_scale, bound,
    obs, reward, terminated, truncated,
):
    """:func:`_post_env` for every env."""
    for i in range(zh.shape[0]):
        _post_env(i, F_out, n_sub, a_vec, a_prev, du_scale, lam, F_ref, F_mean, beta, fault, k_sim, T, zh, meas, phase, f2, p_atm, p_vac, A_a, slug_scale, x_scale, f2_scale, bound, obs, reward, terminated, truncated)


@njit(cache=True, parallel=True)
def _step_parallel(
    n_sub, u_sub, k_sim, z, p_a, s_v, X, NX, NF, NP, Phi, G0, G1, Gw, Cv, Dv, cq, krb,
    act, alpha, A_a, p_atm, dt_sim, atol, multiple, zh, meas, Fz, Gz, HH, Kseq, F_out, fault, work,
    a_vec, a_prev, du_scale, lam, F_ref, F_mean, beta, T, phase, f2, p_vac, slug_scale, x_scale, f2_scale, bound,
    obs, reward, terminated, truncated,
):
    """A whole control step of N envs in one parallel region: advance, then score and observe."""
    for i in prange(z.shape[0]):
        _advance_env(i, work[numba.get_thread_id()], n_sub, u_sub, k_sim, z, p_a, s_v, X, NX, NF, NP, Phi, G0, G1, Gw, Cv, Dv, cq, krb, act, alpha, A_a, p_atm, dt_sim, atol, multiple, zh, meas, Fz, Gz, HH, Kseq, F_out, fault)
        _post_env(i, F_out, n_sub, a_vec, a_prev, du_scale, lam, F_ref, F_mean, beta, fault, k_sim, T, zh, meas, phase, f2, p_atm, p_vac, A_a, slug_scale, x_scale, f2_scale, bound, obs, reward, terminated, truncated)


class MountBatch:
    """N environments' plants, actuators, excitations and observers.

    Arguments:
        config: the validated :class:`EnvConfig`.
        n: number of environments.
    """

    def __init__(self, config: EnvConfig, n: int):
        self.config = config
        self.n = n
        cfg = config
        self.scenario_name, self.scenario = load_scenario(cfg.scenario)
        default = "nominal" if cfg.plant == "true" else "identified"
        params_src = cfg.params if cfg.params is not None else default
        self.params_path = resolve_config(params_src, "mount")
        self.mount, self.sigma, _ = load_result(self.params_path)
        # The observer (and any model-based controller) knows the identified model, also when
        # the plant is the "true" one: the model mismatch is part of the problem.
        self.model_mount = MountParams.from_yaml("identified") if cfg.plant == "true" and cfg.params is None else self.mount
        self.actuator = ActuatorParams.from_yaml(cfg.actuator)
        nl_src = cfg.nonlinear if cfg.nonlinear is not None else ("true" if cfg.plant == "true" else "off")
        self.nonlinear = NonlinearParams.from_yaml(nl_src)
        if cfg.randomize == "sigma" and not self.sigma:
            raise ConfigError(
                f"HydroMount: argument 'randomize': 'sigma' needs a parameter file with a sigma: "
                f"section (an identification result); {self.params_path} has none"
            )
        self.dt_ctrl = 1.0 / cfg.control_rate
        self.multiple = cfg.sim_multiple
        self.dt_sim = self.dt_ctrl / self.multiple
        self.n_ctrl = int(round(self.scenario.duration * cfg.control_rate))
        self.n_pre_ctrl = int(round(_PREROLL * cfg.control_rate))
        self.T = (self.n_pre_ctrl + self.n_ctrl) * self.multiple  # simulation steps in all
        a = self.actuator
        self.act = _consts(a)
        self.alpha = -math.expm1(-self.dt_sim / a.tau_v)
        self.atol = 1e-9 * a.p_atm
        if a.dead_time > 0:
            raise ConfigError("HydroMount: a valve dead time is not supported by the environments yet")
        obs_model = JointModel.of(self.model_mount)
        self.Fz, self.Gz, self.HH = observer_matrices(obs_model.consts, self.dt_ctrl)
        self.R_obs = cfg.sensor_sigma_F**2 + ((self.mount.k_r + self.mount.k_p) * cfg.sensor_sigma_x) ** 2
        self.R_obs = max(self.R_obs, 1e-6)
        b_v = np.array([self.model_mount.A_1 / self.model_mount.m_1, self.model_mount.A_2 / self.model_mount.m_2])
        q = (b_v * self.model_mount.k_p / self.model_mount.A_p * max(cfg.sensor_sigma_x, 1e-8) * self.dt_ctrl) ** 2
        self.Q4 = np.diag([0.0, q[0], 0.0, q[1]])
        # Every env's observer starts from the same covariance, and its recursion does not
        # depend on the data: the gains of all its updates are computed once, here.
        n_updates = self.n_pre_ctrl + self.n_ctrl
        self.Kseq, self.S_obs = observer_gains(
            self.Fz, self.Gz, self.HH, self.Q4, self.R_obs, np.diag((_SLUG_SCALE * 0.5) ** 2), n_updates + 1
        )
        self._alloc()
        # The state arrays are allocated once and only ever written in place, so the kernels'
        # argument tuple for the whole batch is built once too (it is on every step's path).
        self._all_args = self._kernel_args(None)
        self.F_ref = self._reference_rms()

    # ------------------------------------------------------------------ storage

    def _alloc(self):
        n, T = self.n, self.T
        M = T // self.multiple
        self.X = np.zeros((n, T + 1))
        self.phase = np.zeros((n, T + 1))
        self.f2 = np.zeros((n, T + 1))
        self.NX = np.zeros((n, M + 1))
        self.NF = np.zeros((n, M + 1))
        self.NP = np.zeros((n, M + 1))
        self.Phi = np.zeros((n, 4, 4))
        self.G0 = np.zeros((n, 4, 2))
        self.G1 = np.zeros((n, 4, 2))
        self.Gw = np.zeros((n, 4, 2))
        self.Cv = np.zeros((n, 4))
        self.Dv = np.zeros((n, 2))
        self.cq = np.zeros((n, 2))
        self.krb = np.zeros(n)
        self.k_sim = np.zeros(n, dtype=np.int64)
        self.z = np.zeros((n, 4))
        self.p_a = np.full(n, self.actuator.p_atm)
        self.s_v = np.zeros(n)
        self.zh = np.zeros((n, 4))  # the observer's slug-state estimate
        self.meas = np.zeros((n, 3))
        self.fault = np.zeros(n, dtype=np.int64)
        self.F_mean = np.zeros(n)  # the reward's running mean of F_T (see _post_env)
        tau = self.config.reward_tau
        self._beta = -math.expm1(-self.dt_sim / tau) if tau > 0 else 0.0
        self._n_const = np.full(n, self.multiple, dtype=np.int64)
        # Penalise changes on the [0, 1] scale of u (or of duty and phase), not of [-1, 1].
        self._du_scale = 1.0 if self.config.action_type == "onoff" else 0.5
        self._work = np.empty((numba.config.NUMBA_NUM_THREADS, 4, 1))
        # Reused output buffers of _finish (callers copy what they keep).
        self._reward = np.empty(n)
        self._terminated = np.empty(n, dtype=np.bool_)
        self._truncated = np.empty(n, dtype=np.bool_)
        self.drawn: list[dict] = [{} for _ in range(n)]
        self.rpm = np.zeros(n)

    def _set_plant(self, i: int, mount: MountParams) -> None:
        lm = LinearMount.from_params(mount)
        d = Discretisation.of(lm, self.dt_sim)
        self.Phi[i], self.G0[i], self.G1[i], self.Gw[i] = d.Phi, d.G0, d.G1, d.Gw
        self.Cv[i], self.Dv[i] = lm.C[0], lm.D[0]
        nl = self.nonlinear
        self.cq[i] = [nl.c_q1, nl.c_q2] if nl.orifice_turbulence else [0.0, 0.0]
        self.krb[i] = mount.k_r * nl.beta if nl.rubber_stiffening else 0.0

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

    # ------------------------------------------------------------------ episodes

    def reset_one(self, i: int, rng: np.random.Generator, randomize: bool = True, preroll: float | None = None) -> None:
        """Start a new episode for env ``i``; all its randomness comes from ``rng``.
        ``preroll`` overrides the config's pre-roll command (the passive reference uses 0)."""
        cfg = self.config
        mount, drawn = self._draw_mount(rng, randomize)
        self.drawn[i] = drawn
        self._set_plant(i, mount)
        t = (np.arange(self.T + 1) - self.n_pre_ctrl * self.multiple) * self.dt_sim
        ex = realise(self.scenario, t, rng)
        self.X[i], self.phase[i], self.f2[i], self.rpm[i] = ex.x, ex.phase, ex.f2, ex.rpm
        M = self.T // self.multiple
        self.NX[i] = rng.normal(0.0, cfg.sensor_sigma_x, M + 1)
        self.NF[i] = rng.normal(0.0, cfg.sensor_sigma_F, M + 1)
        self.NP[i] = rng.normal(0.0, cfg.sensor_sigma_p, M + 1)
        self.k_sim[i] = 0
        self.z[i] = 0.0
        self.p_a[i] = self.actuator.p_atm
        self.s_v[i] = 0.0
        self.zh[i] = 0.0
        fa0 = self.actuator.A_a * (self.actuator.p_atm - (self.p_a[i] + self.NP[i, 0]))
        self.meas[i] = [self.X[i, 0] + self.NX[i, 0], fa0, 0.0]
        self.fault[i] = 0
        self.F_mean[i] = 0.0
        # Pre-roll with the valve held (at rest by default): the episode starts in steady
        # state, and the reward's running mean starts at the pre-roll's mean force.
        n_pre = self.n_pre_ctrl * self.multiple
        F_pre = self.advance(slice(i, i + 1), np.full((1, n_pre), cfg.preroll_command if preroll is None else preroll), np.array([n_pre]))[0]
        self.F_mean[i] = self._preroll_mean(i, F_pre)

    def _preroll_mean(self, i: int, F_pre: np.ndarray) -> float:
        """Mean force over the whole engine cycles (2nd order) of the pre-roll's second half
        (over that half if it holds none): a part cycle would bias it by up to A / (pi n)."""
        n = F_pre.size
        if n < 2:
            return 0.0
        cyc = np.floor(self.phase[i, 1 : n + 1] / (2 * np.pi))
        h = n // 2
        keep = (cyc > cyc[h]) & (cyc < cyc[-1])
        return float(F_pre[keep].mean()) if keep.any() else float(F_pre[h:].mean())

    def _kernel_args(self, sl: slice | None) -> tuple:
        """The step kernels' arguments after ``(n_sub, u_sub)`` and before ``F_out``: state
        and model of the envs in ``sl`` (views), or of all envs (the arrays) for ``None``."""
        v = (lambda x: x) if sl is None else (lambda x: x[sl])
        a = self.actuator
        return (
            v(self.k_sim), v(self.z), v(self.p_a), v(self.s_v),
            v(self.X), v(self.NX), v(self.NF), v(self.NP),
            v(self.Phi), v(self.G0), v(self.G1), v(self.Gw), v(self.Cv), v(self.Dv), v(self.cq), v(self.krb),
            self.act, self.alpha, a.A_a, a.p_atm, self.dt_sim, self.atol,
            self.multiple, v(self.zh), v(self.meas), self.Fz, self.Gz, self.HH, self.Kseq,
        )

    def advance(self, sl: slice | None, u_sub: np.ndarray, n_sub: np.ndarray) -> np.ndarray:
        """Advance the envs of slice ``sl`` (``None``: all) by ``n_sub`` simulation steps with
        commands ``u_sub``.

        Works on views of the state arrays (no copies). Returns the transmitted force at
        each substep, shape ``(envs in sl, max(n_sub))``.
        """
        F_out = np.zeros(u_sub.shape)
        fault = self.fault if sl is None else self.fault[sl]
        _advance_serial(
            np.ascontiguousarray(n_sub, dtype=np.int64), np.ascontiguousarray(u_sub, dtype=float),
            *(self._all_args if sl is None else self._kernel_args(sl)), F_out, fault, self._work,
        )
        return F_out

    # ------------------------------------------------------------------ reference

    def _reference_rms(self) -> float:
        """RMS of the passive mount's dynamic F_T over one reference episode (seed 0)."""
        self.reset_one(0, np.random.default_rng(0), randomize=False, preroll=0.0)
        n = self.n_ctrl * self.multiple
        F = self.advance(slice(0, 1), np.zeros((1, n)), np.array([n]))[0]
        F = F - F.mean()
        rms = float(np.sqrt(np.mean(F**2)))
        if not (rms > 0 and math.isfinite(rms)):
            raise ConfigError(f"HydroMount: scenario {self.scenario_name!r} gives no transmitted force to score")
        return rms

    # ------------------------------------------------------------------ control steps

    def neutral_actions(self, n: int) -> np.ndarray:
        """(n, k) actions of the pre-roll's valve, as the observation's previous-action rows
        see them: ``2 u - 1`` (-1 at rest) for the continuous and cycle types, 0 for on/off."""
        kind = self.config.action_type
        if kind == "onoff":
            return np.zeros((n, 1))
        return np.full((n, 1 if kind == "continuous" else 2), 2.0 * self.config.preroll_command - 1.0)

    @property
    def obs_dim(self) -> int:
        return OBS_ACTION + (2 if self.config.action_type == "cycle" else 1)

    def commands(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Valve commands per substep for validated ``actions`` of all N envs.

        Returns ``(u_sub (N, S), n_sub (N,), a_vec (N, k))``: ``a_vec`` is the action as the
        observation and the smoothness penalty see it.
        """
        kind = self.config.action_type
        if kind == "continuous":
            if self.n == 1:  # the single env: plain floats are quicker than NumPy here
                a = np.array([[min(max(float(actions.flat[0]), -1.0), 1.0)]])
            else:
                a = np.clip(actions.reshape(self.n, 1), -1.0, 1.0)
            u_sub = np.empty((self.n, self.multiple))
            u_sub[:] = 0.5 * (a + 1.0)
            return u_sub, self._n_const, a
        if kind == "onoff":
            a = actions.reshape(self.n, 1).astype(float)
            u_sub = np.empty((self.n, self.multiple))
            u_sub[:] = a
            return u_sub, self._n_const, a
        a = np.clip(actions.reshape(self.n, 2), -1.0, 1.0)
        return (*self._cycle_commands(0.5 * (a + 1.0)), a)

    def _cycle_commands(self, a: np.ndarray):
        """One period of the 2nd engine order from now: a pulse of ``duty`` starting at
        ``phase`` (fractions of the period, relative to the crank signal's zero)."""
        two_pi = 2 * np.pi
        n_sub = np.zeros(self.n, dtype=np.int64)
        starts = self.k_sim.copy()
        ends = np.empty(self.n, dtype=np.int64)
        for i in range(self.n):
            k = starts[i]
            target = two_pi * (np.floor(self.phase[i, k] / two_pi) + 1.0)
            # the first sample whose phase reaches the next whole cycle (at least one step)
            j = int(np.searchsorted(self.phase[i, k + 1 :], target)) + k + 1
            ends[i] = min(max(j, k + 1), self.T)
            n_sub[i] = ends[i] - k
        S = int(n_sub.max()) if self.n else 0
        u_sub = np.zeros((self.n, S))
        for i in range(self.n):
            k = starts[i]
            ph = self.phase[i, k : k + n_sub[i]] / two_pi
            frac = np.mod(ph - a[i, 1], 1.0)
            u_sub[i, : n_sub[i]] = (frac < a[i, 0]).astype(float)
        return u_sub, n_sub

    def observe(self, a_prev: np.ndarray) -> np.ndarray:
        """Observation rows (N, obs_dim), float32, clipped to +/- OBS_BOUND; see the env docs."""
        zero = np.zeros((self.n, 1))
        return self._finish(zero, np.zeros(self.n, dtype=np.int64), a_prev, a_prev)[0]

    def _finish(self, F_sub, n_sub, a_vec, a_prev):
        a = self.actuator
        obs = np.empty((self.n, self.obs_dim), dtype=np.float32)  # fresh: callers keep it
        reward, terminated, truncated = self._reward, self._terminated, self._truncated
        du_scale = self._du_scale
        _post_serial(
            F_sub, n_sub, np.ascontiguousarray(a_vec, dtype=float), np.ascontiguousarray(a_prev, dtype=float),
            du_scale, float(self.config.reward_lambda), self.F_ref, self.F_mean, self._beta,
            self.fault, self.k_sim, self.T, self.zh, self.meas, self.phase, self.f2,
            a.p_atm, a.p_vac, a.A_a, _SLUG_SCALE, _X_SCALE, F2_SCALE, OBS_BOUND,
            obs, reward, terminated, truncated,
        )
        return obs, reward, terminated, truncated

    def step(self, actions: np.ndarray, a_prev: np.ndarray):
        """Advance all N envs by one control step.

        Returns ``(obs, reward, terminated, truncated, F_sub, n_sub, a_vec)``.
        """
        u_sub, n_sub, a_vec = self.commands(actions)
        obs, reward, terminated, truncated, F_sub = self.advance_and_finish(u_sub, n_sub, a_vec, a_prev)
        return obs, reward, terminated, truncated, F_sub, n_sub, a_vec

    def advance_and_finish(self, u_sub, n_sub, a_vec, a_prev):
        """:meth:`advance` all envs, then :meth:`_finish`; one parallel region for large N.

        Returns ``(obs, reward, terminated, truncated, F_sub)``.
        """
        if self.n < PARALLEL_MIN_ENVS:
            F_sub = self.advance(None, u_sub, n_sub)
            return (*self._finish(F_sub, n_sub, a_vec, a_prev), F_sub)
        a = self.actuator
        F_out = np.zeros(u_sub.shape)
        obs = np.empty((self.n, self.obs_dim), dtype=np.float32)
        a_vec = np.ascontiguousarray(a_vec, dtype=float)
        a_prev = np.ascontiguousarray(a_prev, dtype=float)
        _step_parallel(
            n_sub, u_sub, *self._all_args, F_out, self.fault, self._work,
            a_vec, a_prev, self._du_scale, float(self.config.reward_lambda), self.F_ref, self.F_mean, self._beta, self.T,
            self.phase, self.f2, a.p_vac, _SLUG_SCALE, _X_SCALE, F2_SCALE, OBS_BOUND,
            obs, self._reward, self._terminated, self._truncated,
        )
        return obs, self._reward, self._terminated, self._truncated, F_out
