"""What ``steer caravan learn|validate|transfer`` do, step by step, and the files they write.

The command module parses options and calls these; each returns the report lines it printed
into ``summary.md`` and the files written.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from learners.episodes import ValidationRun
from learners.errors import InputError
from learners.policy import Policy
from sim import atomic
from sim.caravan import experiment as X
from sim.caravan import outputs, tables
from sim.caravan.baseline import lqr_policy
from sim.caravan.env import scene
from sim.caravan.spec import ExperimentSpec, Model, RigSpec, load_experiment, load_rig
from sim.report import Verdict, markdown_grid, share_text, write_summary
from sim.scenario.files import resolve
from sim.tasks.store import Runner

if TYPE_CHECKING:
    from sim.render.live import LiveLearning


def setup(experiment: str, rig: str | None = None, *, model: Model | None = None, mu: float | None = None,
          speed: float | None = None) -> tuple[RigSpec, ExperimentSpec]:
    """Load the experiment file and its rig (``rig`` overrides the experiment's).

    The experiment's own ``rig`` is looked up beside the experiment file first (as ``steer
    scenario check`` does), then as a path or shipped stem. ``model``, ``mu`` (the ``[tyre]``
    table's grip) and ``speed`` [m/s] replace the files' values when given (the command options
    ``--model``, ``--grip``/``--surface``, ``--speed``); the changed rig is checked again.
    """
    for option, name in (("--experiment", experiment), ("--rig", rig)):
        if name is not None and not str(name).strip():
            raise InputError(f"{option}: an empty name; give a file or a shipped name")
    path = resolve(experiment, "experiments")
    exp = load_experiment(path)
    rig_path = resolve(rig, "rigs") if rig else resolve(exp.rig, "rigs", beside=path.parent)
    loaded = load_rig(rig_path, quote=bool(rig))  # the experiment's rig: its values stay out of messages
    if model is not None:
        exp = replace(exp, model=model)
    if mu is not None or speed is not None:
        loaded = replace(loaded, speed=loaded.speed if speed is None else speed,
                         tyre=loaded.tyre if mu is None else replace(loaded.tyre, mu=mu))
        for key, problem in loaded.problems():
            raise InputError(f"--speed/--grip: {rig_path}: {key}: {problem}")
    for key, problem in mismatches(loaded, exp):
        raise InputError(f"{path}: {key}: {problem} of the rig {rig_path}")
    return loaded, exp


def mismatches(rig: RigSpec, exp: ExperimentSpec) -> list[tuple[str, str]]:
    """(key, problem) where the experiment leaves the rig's range: φ beyond the lock, Ψ beyond the jack-knife.

    Learning would start jack-knifed or steered past the lock, and validation starts there fail at once.
    """
    found = []
    for key, values, limit, what in (("start_phi", [exp.start_phi], rig.lock, "steering lock"),
                                     ("phi_edges", exp.phi_edges, rig.lock, "steering lock"),
                                     ("start_psi", [exp.start_psi], rig.jackknife, "jack-knife limit"),
                                     ("psi_edges", exp.psi_edges, rig.jackknife, "jack-knife limit")):
        worst = max(abs(v) for v in values)
        if worst > limit or (key == "start_psi" and worst >= limit):
            found.append((key, f"|{worst:g}°| is beyond the {what} {limit:g}°"))
    nudge = max(abs(a) for a in exp.actions)
    if nudge > 2 * rig.lock:  # φ is clipped to ±lock: a larger nudge is the same action as ±2·lock
        found.append(("actions", f"|{nudge:g}°| is beyond twice the steering lock {rig.lock:g}° (φ never "
                      "leaves ±lock, so a nudge can change it by at most 2·lock)"))
    return found


@dataclass
class CommandReport:
    """Report lines and files of one command."""

    lines: list[str] = field(default_factory=list)
    paths: list[Path] = field(default_factory=list)
    figures: dict[str, float] = field(default_factory=dict)
    learned: X.LearningRun | None = None
    shares: dict[str, list[int]] = field(default_factory=dict)
    chosen: X.Epoch | None = None
    verdict: Verdict | None = None  # of the last validation; finish() writes it and leads with it

    def say(self, text: str) -> None:
        """Add a report line."""
        self.lines.append(text)


@dataclass
class Validation:
    """A policy validated from every start: runs, survivors and failure reasons."""

    starts: list[X.Start]
    runs: list[ValidationRun]
    reasons: dict[int, str]
    hopeless: frozenset[int] = frozenset()  # failed starts the strongest correcting steering cannot save

    @property
    def ok(self) -> int:
        """Starts that did not jack-knife."""
        return X.survivors(self.runs)

    def text(self) -> str:
        """``29/36 (81 %)``."""
        return share_text(self.ok, len(self.runs))


def check(rig: RigSpec, exp: ExperimentSpec, act: Callable[[np.ndarray], int], model: Model,
          keep: bool = False) -> Validation:
    """Validate ``act`` from every start on ``model``; explain each failure."""
    starts = X.starts_of(exp)
    runs = X.validate(rig, exp, act, model=model, starts=starts, keep=keep)
    failed = [k for k, r in enumerate(runs) if r.outcome in X.FAILURES]
    hopeless = frozenset(k for k in failed if X.hopeless(rig, exp, starts[k], model))
    reasons = {k: tables.failure_reason(runs[k], k in hopeless, rig.dt) for k in failed}
    return Validation(starts, runs, reasons, hopeless)


INFEASIBLE_WHY = "even the strongest correcting steering jack-knifes"


def validation_verdict(checked: Validation, model: str, exp: ExperimentSpec, rig: RigSpec) -> Verdict:
    """The verdict of a caravan validation: starts kept from jack-knifing, of those steering could save."""
    feasible = len(checked.runs) - len(checked.hopeless)
    return Verdict("caravan validation", checked.ok, feasible, len(checked.runs), "kept from jack-knifing",
                   INFEASIBLE_WHY,
                   (("validated on", f"{model}, {exp.validate_steps} steps "
                                     f"({exp.validate_steps * rig.dt:g} s) "
                     "from each start"),))


def spread(values: Sequence[float], digits: int = 1) -> str:
    """``mean 31.6 (range 20–36)``; the range to 4 significant digits (``15.25–16.83``)."""
    v = np.asarray(values, dtype=float)
    return f"mean {v.mean():.{digits}f} (range {v.min():.4g}–{v.max():.4g})"


def choose(learned: X.LearningRun, shares: Sequence[int], epoch: int | None) -> int:
    """The chosen epoch: ``epoch`` if given, else the most validation survivors, then longest last 20."""
    if epoch is not None:
        return epoch
    keys = [(shares[e], learned.epochs[e].last_mean, -e) for e in range(len(learned.epochs))]
    return max(range(len(keys)), key=keys.__getitem__)


def learn_report(learned: X.LearningRun, shares: dict[str, list[int]], random: np.ndarray, out: CommandReport,
                 rounds: bool = False) -> None:
    """The headline figures of a learning run (``rounds``: validation-aware, epochs of unequal length)."""
    last = [e.last_mean for e in learned.epochs]
    n = len(X.starts_of(learned.exp))
    dt = learned.rig.dt  # [s] per decision step: seconds beside steps
    out.say(f"random steering: mean episode length {random.mean():.1f} steps ({random.mean() * dt:.1f} s) "
            f"over {random.size} episodes (thesis: about 25)")
    aim = "target ≥ 140" if learned.rule == "egreedy" else "UCB-type rules keep exploring"
    if rounds:
        aim = "the thesis protocol's target ≥ 140 does not apply: an epoch stops once its policy validates"
    how = ", exploring starts" if learned.exp.exploring_starts else ""
    out.say(f"{learned.rule} on {learned.model}{how}: mean length of the last {X.LAST} episodes "
            f"{spread(last)} of {learned.exp.max_steps} steps ({learned.exp.max_steps * dt:g} s) ({aim})")
    for model, s in shares.items():
        out.say(f"validation on {model}, each epoch's policy: {spread(s)} of {n} starts reaching "
                f"{learned.exp.validate_steps} steps ({learned.exp.validate_steps * dt:g} s) (thesis 29/36)")
    out.figures.update(random_mean=float(random.mean()), last20_mean=float(np.mean(last)))
    for model, s in shares.items():
        out.figures[f"validation_{model}_mean"] = float(np.mean(s))


def failures_report(learned: X.LearningRun, runs: Sequence[Sequence[ValidationRun]], out: CommandReport,
                    model: Model = "physics") -> None:
    """Starts that jack-knife under some epoch's policy on ``model``: how often, and why.

    Why: whether the strongest correcting steering saves the start (else it is hopeless), and
    how often learning visited the start's cell in the epochs that fail there.
    """
    rig, exp = learned.rig, learned.exp
    starts = X.starts_of(exp)
    counts = np.sum([[r.outcome in X.FAILURES for r in epoch] for epoch in runs], axis=0)
    failing = sorted((int(k) for k in np.nonzero(counts)[0]), key=lambda k: (-counts[k], starts[k].thesis))
    hopeless = [k for k in range(len(starts)) if X.hopeless(rig, exp, starts[k], model)]
    out.say(f"starts that no steering can save (strongest correcting nudges jack-knife too): "
            f"{', '.join(f'{tables.start_name(k)} (s0 {starts[k].thesis})' for k in hopeless) or 'none'}")
    if not failing:
        out.say("no start fails under any epoch's policy")
    for k in failing:
        s = starts[k]
        bad = [e for e in range(len(runs)) if runs[e][k].outcome in X.FAILURES]
        seen = np.mean([learned.epochs[e].record.visits[s.index] for e in bad])
        kind = "hopeless" if k in hopeless else "recoverable, so the learnt table is at fault"
        out.say(f"  {tables.start_name(k)} (s0 {s.thesis}; φ {s.phi:g}°, Ψ {s.psi:g}°) jack-knifes under "
                f"{counts[k]} of {len(runs)} "
                f"epochs' policies: {kind}; its cell was visited {seen:.0f} times when learning those")


def learn(rig: RigSpec, exp: ExperimentSpec, *, seed: int, out_dir: Path, model: Model | None = None,
          rule: str | None = None, epochs: int | None = None, episodes: int | None = None,
          epoch: int | None = None, films: Sequence[str] = ("mp4", "gif"),
          validation_films: Sequence[str] = ("mp4",),
          progress: Callable[[int, int], None] | None = None, runner: Runner | None = None,
          live: LiveLearning | None = None) -> CommandReport:
    """``steer caravan learn``: learn, validate every epoch, keep the chosen epoch's policy and media.

    The learning film is written in every format of ``films``; the validation film of the chosen
    policy in those of ``validation_films`` that are also in ``films`` (MP4 by default, to keep
    the default run short; ``steer caravan validate`` writes both).

    With ``runner`` the epochs (learning + validation) run as tasks on its executor, with the same
    results (:mod:`sim.caravan.tasks`); ``progress`` then goes unused (the runner counts epochs).
    ``live`` (in-process only) shows every episode as it is learnt; the outputs do not change.
    """
    out = CommandReport()
    if runner is not None or live is not None:
        from sim.caravan.tasks import learn_epochs

        model_name, rule_name = model or exp.model, rule or exp.rule
        models: list[Model] = ["physics"] if model_name == "physics" else ["physics", model_name]
        learned, runs = learn_epochs(rig, exp, seed=seed, model=model_name, rule=rule_name,
                                     epochs=epochs or exp.epochs, episodes=episodes or exp.episodes,
                                     models=models, runner=runner, live=live)
    else:
        learned = X.learn(rig, exp, seed=seed, model=model, rule=rule, epochs=epochs,
                          episodes=episodes, on_episode=progress)
        models = ["physics"] if learned.model == "physics" else ["physics", learned.model]
        runs = {m: [X.validate(rig, exp, e.policy.controller(), model=m) for e in learned.epochs]
                for m in models}
    shares: dict[str, list[int]] = {m: [X.survivors(r) for r in runs[m]] for m in models}
    learn_report(learned, shares, X.random_lengths(rig, exp, seed=seed, model=learned.model), out)
    judge = reference_model(models)
    failures_report(learned, runs[judge], out, judge)
    chosen = choose(learned, shares[judge], epoch)
    kept = learned.epochs[chosen]
    if films:
        kept = X.replay(learned, chosen, set(sample_of(kept)))
    out.learned, out.shares, out.chosen = learned, shares, kept
    out.paths += write_epoch(learned, kept, out_dir, out, films)
    validation_outputs(rig, exp, kept.policy, judge, out_dir, out,
                       [f for f in films if f in validation_films])
    return out


def reference_model(models: Sequence[Model]) -> Model:
    """The model that judges a learning run's epochs: ``tyre`` if validated on, else ``physics``.

    A policy learnt on the kinematics is judged on rigid-body physics (the thesis's protocol);
    one learnt on tyres, on tyres (the most physical model it ran on).
    """
    return "tyre" if "tyre" in models else "physics"


def sample_of(epoch: X.Epoch) -> list[int]:
    """The episodes of ``epoch`` its learning film shows (:func:`sim.render.sample_episodes`, 10)."""
    from sim.render import sample_episodes

    return sample_episodes(epoch.record.lengths.tolist(), k=10)


def write_epoch(learned: X.LearningRun, epoch: X.Epoch, out_dir: Path, out: CommandReport,
                films: Sequence[str]) -> list[Path]:
    """Policy JSON, Tables 4.3.1–4.3.2, P21, Figures 4.3.2–4.3.3 and the learning film of one epoch."""
    out_dir.mkdir(parents=True, exist_ok=True)
    pol = epoch.policy
    paths = [pol.save(out_dir / "policy.json")]
    broken, pairs, _ = X.symmetry(pol)
    out.say(f"chosen epoch {epoch.index}: last-{X.LAST} mean {epoch.last_mean:.1f}; P̄21 "
            f"{epoch.record.p21_bar[-1]:.3f}; antidiagonal symmetry broken in {broken} of {pairs} cell pairs "
            f"(thesis Table 4.3.2: {tables.thesis_symmetry_breaks()})")
    out.figures.update(symmetry_broken=broken, p21_bar=float(epoch.record.p21_bar[-1]))
    tag = f"{learned.rule}, {learned.model}, epoch {epoch.index}"
    mirror = "thesis, as printed (its Ψ sign is the mirror of ours)"
    paths.append(atomic.write_text(out_dir / "table_4_3_1_visits.md", tables.visits_markdown(
        epoch.table(), pol, f"Table 4.3.1: visits to states ({tag})") + tables.thesis_beside(
        tables.THESIS_VISITS, pol, f"Table 4.3.1, {mirror}")))
    paths.append(atomic.write_text(out_dir / "table_4_3_2_policy.md", tables.policy_markdown(
        pol, f"Table 4.3.2: deterministic policy Δφ [°] ({tag})") + tables.thesis_beside(
        tables.THESIS_POLICY, pol, f"Table 4.3.2, {mirror}", signed=True)))
    grid = pol.grid
    p21 = [[f"{v:.2f}" for v in row] for row in tables.top_down(epoch.p21.reshape(grid.shape))]
    rows, cols = tables.grid_labels(pol)
    paths.append(atomic.write_text(out_dir / "p21.md", markdown_grid(
        f"P21 per state ({tag}); P̄21 = {epoch.record.p21_bar[-1]:.4f}", rows, cols, p21, "φ \\ Ψ")
        + f"\nP21: how sure the learner is of its best action in each state (see the glossary). "
          f"{tables.ROWS_NOTE}\n"))
    paths += outputs.learning_figures(learned, epoch, out_dir)
    if films:
        paths += outputs.learning_films(scene(learned.rig, learned.exp.max_steps), epoch, out_dir, films,
                                      title=f"caravan learning ({tag})")
    return paths


def validation_outputs(rig: RigSpec, exp: ExperimentSpec, policy: Policy, model: Model, out_dir: Path,
                       out: CommandReport, films: Sequence[str], layout: str = "grid",
                       phase: tuple[float, float] | None = None, jitter: int = 0,
                       seed: int = 0) -> Validation:
    """Table 4.3.3, share, failures, Figure 4.3.4 and the validation film of ``policy`` on ``model``.

    ``jitter`` > 1: also ``jitter`` perturbed copies of each start (:mod:`sim.caravan.jitter`, from
    ``seed``), their share of the feasible copies kept with its 95 % Wilson interval.
    """
    checked = check(rig, exp, policy.controller(), model, keep=True)
    base = check(rig, exp, lqr_policy(rig, exp.actions)[0], model, keep=True)
    out.say(f"validation of the policy on {model}: {checked.text()} starts reach {exp.validate_steps} steps "
            f"({exp.validate_steps * rig.dt:g} s); "
            f"LQR baseline (linearised A2.5.1, nearest nudge): {base.text()}")
    for k in sorted(checked.reasons, key=lambda k: checked.starts[k].thesis):
        s = checked.starts[k]
        out.say(f"  fails: {tables.start_name(k)} (s0 {s.thesis}; φ {s.phi:g}°, Ψ {s.psi:g}°): "
                f"{checked.reasons[k]}")
    out.figures.update(validation_ok=checked.ok, baseline_ok=base.ok)
    out.verdict = validation_verdict(checked, model, exp, rig)
    if jitter > 1:
        out.verdict = replace(out.verdict, facts=(*out.verdict.facts, jittered(rig, exp, policy, model, out,
                                                                               jitter, seed)))
    meta = policy.meta
    title = f"Table 4.3.3: validation on {model} of {meta.get('rule', '')} epoch {meta.get('epoch', '')}"
    out.paths.append(atomic.write_text(out_dir / "table_4_3_3_validation.md", tables.validation_markdown(
        checked.starts, checked.runs, policy, exp, checked.reasons, title) + f"\nshare: {checked.text()}; "
        f"LQR baseline: {base.text()}\n"))
    k = _phase_start(checked.starts, exp, phase)
    out.paths.append(outputs.phase_figure(checked.starts[k], checked.runs[k], out_dir,
                                        [("LQR baseline", base.runs[k])], number=k + 1))
    if films:
        feasible = len(checked.runs) - len(checked.hopeless)
        title = (f"caravan validation on {model}: {checked.ok} of {feasible} feasible kept "
                 f"({len(checked.runs)} starts)")
        out.paths += outputs.validation_media(scene(rig, exp.validate_steps), checked.starts, checked.runs,
                                            out_dir, layout=layout, formats=films, title=title)
    return checked


def jittered(rig: RigSpec, exp: ExperimentSpec, policy: Policy, model: Model, out: CommandReport, copies: int,
             seed: int) -> tuple[str, str]:
    """Validate ``copies`` jittered copies of each start: say the share, return the verdict's fact."""
    from sim.caravan.jitter import jittered_starts, sizes_text
    from sim.report import interval_text

    starts = jittered_starts(exp, X.starts_of(exp), copies, seed)
    runs = X.validate(rig, exp, policy.controller(), model=model, starts=starts)
    hopeless = sum(r.outcome in X.FAILURES and X.hopeless(rig, exp, s, model) for s, r in zip(starts, runs,
                                                                                             strict=True))
    kept, feasible = X.survivors(runs), len(starts) - hopeless
    share = interval_text(kept, feasible)
    out.say(f"jittered starts ({copies} copies of each, {sizes_text(exp)}, seed {seed}): kept {share} of the "
            f"feasible copies from jack-knifing; {kept} of {len(starts)} copies in all")
    return f"jittered starts (×{copies}, 95 % Wilson interval)", f"{share} feasible copies kept"


def _phase_start(starts: Sequence[X.Start], exp: ExperimentSpec, phase: tuple[float, float] | None) -> int:
    """Index of the start nearest ``phase`` (default: nearest the learning start, thesis s0 = 35)."""
    phi, psi = phase or (exp.start_phi, exp.start_psi)
    return min(range(len(starts)), key=lambda k: (math.hypot(starts[k].phi - phi, starts[k].psi - psi),
                                                  starts[k].thesis))  # hypot: no overflow at ±1e300°


def finish(out: CommandReport, out_dir: Path, title: str, *, kind: str = "caravan learn",
           policy: Path | None = None, options: str = "") -> Path:
    """Write ``verdict.json`` and ``summary.md`` (the report lines, :func:`sim.report.write_summary`).

    The verdict (of the last validation) leads the lines; its next commands name ``policy``
    (default: ``out_dir/policy.json``) and the command ``options`` (``--experiment FILE``).
    """
    if out.verdict is not None:
        shown = (policy or Path(out_dir) / "policy.json").as_posix()
        facts = out.verdict.facts
        if out.learned is not None and out.chosen is not None:
            learned = out.learned
            episodes = sum(e.record.episodes for e in learned.epochs)
            facts = (("learning", f"{len(learned.epochs)} epochs, {episodes} episodes in all; epoch "
                                  f"{out.chosen.index} kept"),
                     *facts, ("confidence in the learnt actions, P̄21 (5.8.3)",
                              f"{out.chosen.record.p21_bar[-1]:.3f}"))
        out.verdict = replace(out.verdict, kind=kind, facts=facts,
                              next=tuple(caravan_next(out.verdict.status, shown, options, out.learned)))
        out.paths.append(out.verdict.write(out_dir))
        out.lines.insert(0, out.verdict.headline())
    path = write_summary(out_dir, title, out.lines)
    out.paths.append(path)
    return path


def caravan_next(status: str, policy: str, options: str,
                 learned: X.LearningRun | None) -> list[tuple[str, str]]:
    """Commands that follow from a caravan result (``status`` of its :class:`Verdict`)."""
    if status == "all":
        out = [(f"steer caravan robustness {policy}{options}", "where it still works: every start at other "
                "speeds and grips, on tyres"),
               (f"steer caravan validate {policy}{options} --surface ice --speed -2",
                "faster on ice, where the tyres slide"),
               (f"steer policy export {policy} --lang js -o {Path(policy).parent.as_posix()}/export",
                "a folder a game drops in (C, C#, GDScript or JavaScript)")]
        if learned is not None and learned.model != "tyre":
            out.insert(1, (f"steer caravan learn --model tyre{options}", "learn on tyres: a policy that "
                           "knows the slide holds on low grip"))
        return out
    return [(f"steer caravan learn --budget 4000{options}", "more learning episodes per epoch"),
            (f"steer caravan learn --seeds 3{options}", "keep the best of three independent runs"),
            (f"steer caravan learn --model tyre{options}", "learn on the tyres a validation slides on")]
