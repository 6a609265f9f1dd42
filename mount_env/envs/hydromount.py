"""The hydraulic engine mount with its pneumatic actuator, as a Gymnasium environment."""

from __future__ import annotations

import copy
import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .config import EnvConfig
from .core import FAULTS, TAB_EKF_ERROR, TAB_RESETS, TAB_Z_TRUE, MountBatch
from .observation import OBS_BOUND, action_size
from .options import episodes_from_options, plain_seed
from .render import EpisodeTrace, FrameRenderer, HumanWindow
from .surface import ControllerSurface

__all__ = ["HydroMountEnv", "action_space_for", "observation_space_for", "validate_actions"]


def _padded(values: np.ndarray, width: int) -> np.ndarray:
    """``values`` (a copy) padded with zeros to ``width``: a step's arrays have one length (the
    step's samples at most), the first ``info["n_sub"]`` valid. Zeros, not NaN: Gymnasium's
    checker compares infos for equality, and NaN equals nothing."""
    if values.size == width:
        return values.copy()
    out = np.zeros(width)
    out[: values.size] = values
    return out


def action_space_for(action_type: str) -> spaces.Space:
    """The action space of each action type (see :class:`HydroMountEnv`)."""
    if action_type == "continuous":
        return spaces.Box(-1.0, 1.0, (1,), np.float32)
    if action_type == "onoff":
        return spaces.Discrete(2)
    return spaces.Box(-1.0, 1.0, (2,), np.float32)


def observation_space_for(obs_dim: int) -> spaces.Box:
    return spaces.Box(-OBS_BOUND, OBS_BOUND, (obs_dim,), np.float32)


def validate_actions(actions: Any, action_type: str, n: int, out: np.ndarray | None = None,
                     batched: bool = False) -> np.ndarray:
    """Check actions of ``n`` envs (``batched``: of a vector env, shape (n, k); else of one
    env, shape (k,)); returns them as a float array of shape (n, k), written into ``out``
    when given (whose numbers are undefined after a refusal: the next step rewrites them).

    Raises:
        ValueError: wrong shape, non-finite values, or (on/off) not 0 or 1. Out-of-bounds
            continuous values are clipped, not refused (documented in the env).
    """
    out = np.empty((n, action_size(action_type))) if out is None else out
    if (not batched and action_type == "continuous" and type(actions) is np.ndarray and actions.shape == (1,)
            and actions.dtype.kind == "f"):
        v = float(actions[0])  # the common case, quickly
        if not math.isfinite(v):
            raise ValueError(f"action: got {_shown(actions)}, expected finite numbers")
        out[0, 0] = v
        return out
    if (batched and action_type != "onoff" and type(actions) is np.ndarray and actions.dtype.kind == "f"
            and actions.shape == out.shape):  # a policy's batch, quickly: no temporary arrays
        np.copyto(out, actions)
        if not (math.isfinite(out.min()) and math.isfinite(out.max())):  # (a NaN anywhere makes both NaN)
            raise ValueError(f"action: got {_shown(actions)}, expected finite numbers")
        return out
    out[:] = _checked(actions, action_type, n, batched)
    return out


def _shown(actions: Any) -> str:
    """An action as an error message shows it: on one line, and short."""
    text = " ".join(repr(actions).split())
    return text if len(text) <= 200 else text[:200] + " ..."


def _shapes(n: int, k: int, batched: bool, action_type: str) -> tuple[tuple[int, ...], ...]:
    """The shapes actions of ``k`` components may come in: for one env (k,), or a number
    when k = 1; for a batch of ``n`` its action space's shape, as a policy or the Space's
    ``sample`` gives them: (n, k) of a Box (continuous, cycle), (n,) of the on/off
    ``MultiDiscrete``. Another shape holding as many numbers (a (1, 1) array for one env's
    (1,), an (n,) array for a continuous batch's (n, 1), an (n, 1) array for the on/off
    batch's (n,)) is refused, not reshaped."""
    if batched:
        return ((n,),) if action_type == "onoff" else ((n, k),)
    return ((k,), ()) if k == 1 else ((k,),)


def _checked(actions: Any, action_type: str, n: int, batched: bool) -> np.ndarray:
    """The actions as numbers: real numbers only (not text such as ``"0.5"``, not complex);
    on/off also takes booleans, as ``Discrete(2).contains(True)`` does."""
    raw = np.asarray(actions)
    if raw.dtype.kind not in ("biuf" if action_type == "onoff" else "iuf"):
        expected = "values in {0, 1} (or booleans)" if action_type == "onoff" else "real numbers"
        raise ValueError(f"action: got {_shown(actions)} ({raw.dtype}), expected {expected}")
    k = action_size(action_type)
    shapes = _shapes(n, k, batched, action_type)
    if raw.shape not in shapes:  # so it holds n * k numbers
        raise ValueError(f"action: got shape {raw.shape}, expected {shapes[0]}")
    if action_type == "onoff":
        a = raw.reshape(n)
        if not np.all(np.isin(a, (0, 1))):
            raise ValueError(f"action: got {_shown(actions)}, expected 0 (valve to atmosphere) or 1 (to vacuum)")
        return a.astype(float).reshape(n, 1)
    a = raw.astype(float)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"action: got {_shown(actions)}, expected finite numbers")
    return a.reshape(n, k)


class HydroMountEnv(ControllerSurface, gym.Env):
    """
    ## Description

    A hydraulic engine mount (Turnip, Hong & Park 2009, Eqs. 1-5) between an engine and the
    chassis, with a pneumatic actuator: a solenoid valve switches an air chamber between
    atmosphere and a vacuum tank, and the chamber pressure pushes on the fluid of orifice 2.
    The engine shakes the mount (an engine scenario: idle, run-up, road input); the agent
    drives the valve to reduce the force transmitted to the chassis. It sees the mount
    through sensors and an online extended Kalman filter, as a production controller would.

    Each step the plant is simulated at ``control_rate * sim_multiple`` Hz (exact
    discretisation of the mount, exact valve lag, backward-Euler chamber), the sensors
    (``x``, ``F_T``, ``p_a``, with Gaussian noise) are sampled at ``control_rate`` and the
    EKF (the identification issue's joint filter with the identified parameters held)
    updates its estimate of the fluid-slug states; with ``observer="joint"`` the same
    joint filter estimates the five unknown parameters too, online, per env.

    ## Action Space

    | id | action type | space | meaning |
    |----|-------------|-------|---------|
    | `mount_env/HydroMount-v0` | continuous | `Box(-1, 1, (1,), float32)` | valve command `u = (a + 1)/2` in [0, 1] (0: to atmosphere, 1: to vacuum), held over the step; values outside [-1, 1] are clipped |
    | `mount_env/HydroMountOnOff-v0` | onoff | `Discrete(2)` | on/off solenoid: 0 to atmosphere, 1 to vacuum |
    | `mount_env/HydroMountCycle-v0` | cycle | `Box(-1, 1, (2,), float32)` | one step per period of the 2nd engine order: `a -> (duty, phase) = (a + 1)/2`, a valve pulse of `duty` of the period starting `phase` of a period after the crank signal's zero; clipped to [-1, 1] |

    NaN or infinite actions, actions of the wrong shape and on/off actions other than 0 or 1
    raise ``ValueError``. Where the action has one component, a single number (a Python or
    NumPy scalar, a 0-d array) is taken as well as the space's ``(1,)``.

    ## Observation Space

    `Box(-100, 100, (13,), float32)` (14 for the cycle type; 5 more, 18 and 19, with
    ``observer="joint"``), clipped to the bounds:

    | row | observation | scale |
    |-----|-------------|-------|
    | 0 | EKF estimate of slug-1 displacement `x_1` | 1 mm |
    | 1 | EKF estimate of slug-1 velocity `x_1'` | 0.1 m/s |
    | 2 | EKF estimate of slug-2 displacement `x_2` | 1 mm |
    | 3 | EKF estimate of slug-2 velocity `x_2'` | 0.1 m/s |
    | 4 | measured engine displacement `x` (dynamic) | 0.1 mm |
    | 5 | measured transmitted force `F_T` (dynamic) | `F_ref` |
    | 6 | measured chamber pressure, -1 at vacuum, +1 at atmosphere | (p_atm - p_vac)/2 |
    | 7 | sin of the 2nd-order engine phase | 1 |
    | 8 | cos of the 2nd-order engine phase | 1 |
    | 9 | sin of the 4th-order engine phase (twice the 2nd-order one) | 1 |
    | 10 | cos of the 4th-order engine phase | 1 |
    | 11 | 2nd-order engine frequency | 100 Hz |
    | 12 (, 13) | previous action | 1 |
    | 13-17 (14-18 cycle) | `observer="joint"` only: estimates of `c_1, k_1, c_2, k_2, k_p` as `p_hat / p_model - 1` | 1 (relative) |

    The row numbers are named in :mod:`mount_env.envs.observation` (``OBS_F_T``, ...;
    ``obs_params(action_type)`` the parameter rows' slice, ``OBS_PARAM_NAMES`` their order);
    controllers use those names. With the joint observer rows 0-3 are its slug-state
    estimates.

    No privileged state is observed; the true state is in ``info``.

    ## Rewards

    | term | value |
    |------|-------|
    | vibration | `-((F_T,dyn - m) / F_ref)^2`, mean over the step's simulation samples; `m` is the force's running mean (first order, time constant `reward_tau`) |
    | valve activity | `-lambda * (change of u)^2` (continuous, on/off); of `(duty, phase)` for the cycle type |
    | numerical fault | `-100` on the terminating step |

    ``F_ref`` is the RMS of the passive mount's transmitted force on the scenario (a
    reference episode, seed 0), so a passive mount earns about -1 per step. The running mean
    is removed because a valve open on average shifts the static load on the chassis (by
    about one ``F_ref`` at 50 % duty on idle), and a static load is not vibration: the
    benchmark's scores remove each signal's mean too (docs/control.md). ``reward_tau=0``
    scores the raw dynamic force.

    ## Starting State

    Each episode draws the scenario's randomness (engine phase, rpm for ``idle-random``,
    road input, sensor noise, plant parameters under domain randomisation) from the env's
    ``np_random``, then simulates 0.2 s with the valve held at ``preroll_command`` (at rest by
    default), so that the mount, the chamber and the EKF start in steady state. The reward's
    running mean starts at the mean force of the pre-roll's second half.

    ## Episode End

    | kind | when |
    |------|------|
    | truncation | the scenario's duration has passed (1 s idle, 2 s idle-load, 3 s run-up: `n_steps` control steps; the cycle type at the same end); the registration sets no `max_episode_steps` |
    | termination | a numerical fault: non-finite plant state, or the EKF diverged (the states observer); ``info["fault"]`` says which |

    The joint observer does not end an episode when it diverges (a non-finite or
    non-positive variance, a non-finite estimate, or a parameter estimate beyond a factor
    100 of the model's): it restarts from the model's parameters and goes on, and
    ``info["observer_resets"]`` counts its restarts in the episode.

    ## Arguments

    | argument | default | meaning |
    |----------|---------|---------|
    | `scenario` | `"idle"` | engine scenario: a name in `configs/scenarios/` (`idle`, `idle-random`, `idle-load`, `runup`, `road`, `runup-full`), a YAML path or a `ScenarioParams`; or several (a list, or names joined by commas, `"idle,runup"`): each episode draws one, uniformly, from its own random stream, and ends at that scenario's end |
    | `model` | `None` | the mount the observer (and model-based controllers, through `env.model`) knows: a mount file, an identification result or a `MountParams`; `None`: the shipped identified mount (`configs/mount/identified.yaml`) |
    | `plant` | `"model"` | the mount simulated: `"model"` (the model itself, linear), `"identified"` (the shipped identified mount), `"true"` (the virtual rig's own mount: `nominal`, nonlinear aspects on), a mount file or a `MountParams` |
    | `params` | `None` | the earlier form of `model=FILE` with the plant the model (with `plant="true"`: that file with the true plant's nonlinear aspects); not together with `model` |
    | `actuator` | `"pneumatic"` | the plant's actuator: a file or an `ActuatorParams` |
    | `nonlinear` | `None` | nonlinear aspects (`"off"`, `"true"`, a path, a `NonlinearParams`); default per `plant` (on for `"true"`) |
    | `action_type` | `"continuous"` | `"continuous"`, `"onoff"`, `"cycle"` (set by the registered id) |
    | `observer` | `"states"` | `"states"`: the slug states, the model's parameters held (precomputed gains); `"joint"`: the slug states and `c_1, k_1, c_2, k_2, k_p`, by the identification's joint EKF per env, each episode from the model's values (20 % 1-sigma, a random walk of 5 %/sqrt(s)); 5 more observation rows |
    | `control_rate` | `1000.0` | control and sensor rate, Hz |
    | `sim_multiple` | `5` | simulation steps per control step (integer) |
    | `reward_lambda` | `0.1` | weight of the valve-activity penalty |
    | `reward_tau` | `0.1` | time constant of the running mean taken off `F_T` in the reward, s (0: none) |
    | `preroll_command` | `0.0` | valve command held over the 0.2 s pre-roll (continuous type only; the benchmark and the passive baseline use 0). Training with 0.5 starts episodes where a periodic command around 0.5 lives, so the policy is not taught to avoid the one-off static-load step of leaving the rest position |
    | `sensor_sigma_x`, `sensor_sigma_F`, `sensor_sigma_p` | `1e-6`, `0.1`, `50.0` | sensor noise (m, N, Pa) |
    | `randomize` | `None` | domain randomisation of the plant per episode: `"sigma"` (log-normal with the model's identification 1-sigma) or `"ranges"` (uniform within `randomize_ranges`; `randomize_scale` x the widest range must stay below 1) |
    | `randomize_scale` | `1.0` | multiplies the sigmas or ranges |
    | `randomize_ranges` | `None` | `{parameter: relative half-range}`, e.g. `{"k_p": 0.1}` |
    | `randomize_nonlinear` | `0.0` | 0: off; `f >= 1`: per episode the orifice turbulence and the rubber stiffening are on, each strength (`c_q1`, `c_q2`, `beta`) log-uniform in `[1/f, f]` x the env's (the `"true"` plant's where the env's are off) |
    | `randomize_actuator` | `0.0` | 0: off; `h <= 0.5`: per episode the actuator unit's `p_vac`, `V_a`, `C` and `tau_v` each uniform in `[1 - h, 1 + h]` x the env's |
    | `render_mode` | `None` | `"rgb_array"` or `"human"` |

    Bad arguments raise :class:`mount_env.ConfigError` at construction, naming the argument
    and the value.

    ## Info

    | key | value |
    |-----|-------|
    | `F_T` | transmitted force at each simulation sample of the step, N: the first `n_sub` of an array as long as a step can be (the cycle type's longest period; zeros beyond), so that every step's arrays have one length |
    | `n_sub` | the step's simulation samples (fewer than `sim_multiple` only on a fault; the cycle type: one engine period) |
    | `t_sim`, `phase_sim` | time [s] and 2nd-order engine phase [rad] of those samples (n,) |
    | `u` | mean valve command of the step, in [0, 1] |
    | `valve`, `p_a` | valve position and chamber pressure [Pa] at the step's end |
    | `phase`, `f2`, `t` | 2nd engine order (phase [rad], frequency [Hz]) and time [s] at the step's end |
    | `z_true`, `ekf_error` | true slug state and the estimate's error (privileged: not observed) |
    | `F_ref` | the episode's scenario's passive RMS force, N (of the configured plant: randomised or given plants keep it) |
    | `fault` | on termination, why |
    | `observer_resets` | `observer="joint"` only: the joint observer's restarts in the episode so far |

    At reset: ``params`` (the plant parameters drawn, when randomised), ``rpm``, ``F_ref``,
    ``scenario`` (the episode's scenario's name).

    ## Reset options

    ``reset(options=...)`` fixes what the episode would draw (see :mod:`mount_env.envs.options`):

    | key | value |
    |-----|-------|
    | `scenario` | a scenario name, path or `ScenarioParams` (a new one is added; longer ones grow the buffers) |
    | `plant` | a `MountParams`, a mount file, or a mapping of fields replacing the plant's (`{"k_p": 2.4e4}`) |
    | `nonlinear` | a `NonlinearParams`, `"true"`/`"off"`/a path, or a mapping of its fields |
    | `actuator` | an `ActuatorParams` or a mapping; only `p_vac`, `V_a`, `C`, `tau_v` may differ |

    A given part skips its randomisation; the rest is drawn as configured.

    ## Methods and attributes for controllers

    | name | what |
    |------|------|
    | `model` | the mount the observer knows (`MountParams`): model-based controllers design on it, never on the plant |
    | `actuator_params` | the actuator (`ActuatorParams`) |
    | `control_rate`, `sim_rate`, `n_steps` | control rate [Hz], simulation rate [Hz], control steps of the current episode |
    | `scenario`, `scenario_name` | the current episode's scenario (`ScenarioParams`) and its name |
    | `observation()` | the current observation (as the last `reset` or `step` returned it) |
    | `clone()` | an independent copy of the env in its current state: the same episode from here on |

    ## Rendering

    ``render_mode="rgb_array"``: ``render()`` gives a ``(384, 512, 3)`` uint8 frame of the last
    0.2 s of simulated time (0 to 0.2 s until the episode is that long): ``F_T`` at every
    simulation sample over the band ``+/- sqrt(2) F_ref`` (the passive mount's amplitude), and
    under it, on the same time axis, ``p_a`` at each step's end. It is drawn in NumPy
    (:mod:`mount_env.envs.render`; no matplotlib), at a cost that does not grow with the
    episode; the same episode draws the same bytes. ``"human"``: the same frames in one
    matplotlib window, which every ``step`` updates.

    Frames and time: a frame is meant per step (as ``gymnasium.wrappers.RecordVideo`` takes
    them), and each moves the picture on by the step's simulated time, ``1/control_rate`` (the
    cycle type: one period of the 2nd engine order). ``metadata["render_fps"]`` = 30 is the
    rate such a video plays at, so it plays in slow motion at ``30 / control_rate`` x real
    time: 0.03 x at the default 1 kHz (a 1 s episode is 1000 frames, 33 s of video; a moment
    crosses the frame in 200 frames, 6.7 s). The cycle type's video plays at 30 periods a
    second, about 1.2 x real time at idle (25 Hz).

    ## Version History

    * v0: initial version. Before the first release the reward's vibration term became the
      force less its running mean (``reward_tau``) and the 4th-order phase (rows 9, 10) joined
      the observation; then the model and the plant became separate arguments (``model``,
      ``plant="model"`` by default; ``params`` keeps its meaning), episodes end with the
      scenario (no registered step limit), and ``info`` gained ``t_sim`` and ``phase_sim``;
      then scenario lists, ``reset(options=...)`` and the randomisation of the nonlinear
      aspects and of the actuator unit (all off by default: episodes as before, bit for bit);
      then the ``observer`` argument (``"states"`` by default, unchanged; ``"joint"`` adds
      the parameter rows and ``info["observer_resets"]``).
    """

    # render_fps: a video of one frame per step plays at 30 / control_rate x real time (Rendering, above)
    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 30}

    def __init__(self, render_mode: str | None = None, **kwargs: Any):
        self.config = EnvConfig.of(kwargs)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            from ..errors import ConfigError

            raise ConfigError(
                f"HydroMount: argument 'render_mode': got {render_mode!r}, expected None, 'rgb_array' or 'human'"
            )
        self.render_mode = render_mode
        self.core = MountBatch(self.config, 1)
        self.action_space = action_space_for(self.config.action_type)
        self.observation_space = observation_space_for(self.core.out.obs.shape[1])
        self._trace = EpisodeTrace() if render_mode is not None else None
        self._renderer: FrameRenderer | None = None
        self._window = HumanWindow() if render_mode == "human" else None
        self._started = False  # a step needs a reset first

    # ------------------------------------------------------------------ for controllers
    # (model, actuator_params, control_rate, sim_rate, n_steps: ControllerSurface)

    def observation(self) -> np.ndarray:
        """The current observation (13,) or (14,); 5 rows more with the joint observer; float32."""
        return self.core.observe()[0]

    def clone(self) -> HydroMountEnv:
        """An independent copy in the current state: stepping it plays the same episode on."""
        return copy.deepcopy(self)

    # ------------------------------------------------------------------ Gymnasium

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        (episode,) = episodes_from_options(self.core, options, 1)
        super().reset(seed=plain_seed(seed))
        self.core.reset_one(0, self.np_random, episode=episode)
        self._started = True
        if self._trace is not None:
            self._trace.clear()
        info = {"params": dict(self.core.drawn[0]), "rpm": float(self.core.rpm[0]), "F_ref": self.core.F_ref,
                "scenario": self.core.scenario_name}
        return self.core.observe()[0], info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        c = self.core
        st = c.state
        k0 = int(st.k_sim[0])
        if not self._started:
            raise RuntimeError("HydroMount: step() before the first reset(); call reset() first")
        if k0 >= c.T or st.fault[0]:
            raise RuntimeError("HydroMount: step() after the episode ended; call reset() first")
        validate_actions(action, self.config.action_type, 1, out=c.actions)
        c.run_step()
        out = c.out
        row = out.table[:, 0].copy()  # the state entries are views of this copy, the numbers floats
        reward, terminated, truncated, n, valve, p_a, u, phase, f2, _k, t = row[:TAB_Z_TRUE].tolist()
        n = int(n)
        info = {
            "F_T": _padded(out.F[0, :n], out.F.shape[1]),
            "t_sim": _padded(out.t[0, :n], out.F.shape[1]),
            "phase_sim": _padded(out.phase[0, :n], out.F.shape[1]),
            "n_sub": n,
            "F_ref": c.F_ref,
            "z_true": row[TAB_Z_TRUE:TAB_EKF_ERROR],
            "ekf_error": row[TAB_EKF_ERROR:TAB_RESETS],
            "valve": valve,
            "p_a": p_a,
            "u": u,
            "phase": phase,
            "f2": f2,
            "t": t,
        }
        if self.config.observer == "joint":
            info["observer_resets"] = int(row[TAB_RESETS])
        if terminated:
            info["fault"] = FAULTS[int(st.fault[0])]
        if self._trace is not None:
            self._trace.add_step(info["t_sim"][:n], info["F_T"][:n], info["t"], p_a)
            if self.render_mode == "human":
                self.render()
        return out.obs[0].copy(), reward, terminated != 0.0, truncated != 0.0, info

    def render(self) -> np.ndarray | None:
        """The frame of the episode now (see Rendering in the class docstring).

        Returns:
            ``render_mode="rgb_array"``: a ``(384, 512, 3)`` uint8 RGB array, the last 0.2 s
            of simulated time. ``"human"``: None (the frame is shown in the env's window,
            which ``step`` updates by itself). No render mode: None, with a warning.
        """
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        if self._renderer is None:
            self._renderer = FrameRenderer((self.actuator_params.p_vac, self.actuator_params.p_atm))
        frame = self._renderer.frame(self._trace, self.core.F_ref)
        if self._window is not None:
            self._window.show(frame)
            return None
        return frame

    def close(self) -> None:
        """Close the ``human`` window, if open."""
        if self._window is not None:
            self._window.close()
