"""A model run into an output directory: what ``ddaframe run``, ``resume`` and ``sweep``
share (history, ParaView series, probes, checkpoints, progress, the final files, the
summary and the manifest; docs/output.md lists every file)."""
from __future__ import annotations

import signal
import time
from dataclasses import dataclass
from pathlib import Path

from .errors import HealthStop


class Signalled(Exception):
    """SIGINT or SIGTERM arrived; raised at the end of the step it arrived in."""

    def __init__(self, signum: int, step: int):
        self.signum, self.step = signum, step
        self.name = signal.Signals(signum).name
        super().__init__(f"stopped by {self.name} at the end of step {step}")


class StopOnSignals:
    """While a run is going, SIGINT and SIGTERM only ask it to stop: the step in progress
    ends, then ``check`` raises ``Signalled`` so that the outputs are written."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self, active: bool = True):
        self.active = active            # signal handlers can only be set in the main thread
        self.received: list[int] = []

    def __enter__(self):
        self.received = []
        self._old = ({s: signal.signal(s, lambda signum, frame: self.received.append(signum))
                      for s in self.SIGNALS} if self.active else {})
        return self

    def check(self, model) -> None:
        if self.received:
            raise Signalled(self.received[0], model.step_count)

    def __exit__(self, *exc):
        for s, handler in self._old.items():
            signal.signal(s, handler)
        return False


@dataclass
class RunOutcome:
    summary: dict
    wall_s: float
    stop: HealthStop | None = None       # a health check stopped the run (last good state kept)
    signalled: Signalled | None = None   # a signal stopped it at the end of a step

    @property
    def status(self) -> str:
        return "stopped" if self.stop else "signalled" if self.signalled else "finished"


def _kept_through(model, every: int) -> int:
    """The last step of the rows (or frames) on the grid of ``every`` that a resume at the
    model's step keeps: that step if it is on the grid or the last one (the run that was
    not interrupted writes both), else the one before (a run stopped by a signal writes a
    row and a frame of the step it stopped at, which the straight run does not have)."""
    return model.step_count if model.on_grid(every) or model.finished else model.step_count - 1


def run_to_directory(model, out: Path, *, scene_path: Path, probes=None, resumed: bool = False,
                     progress=None, checkpoint_every: int | None = None, keep: int = 3,
                     handle_signals: bool = True) -> RunOutcome:
    """Run ``model`` to its planned steps, writing the outputs into ``out`` (which exists).

    After a resume (``resumed``) the history and the series continue the rows and frames
    of the run that was not interrupted, kept up to the model's step (``_kept_through``).
    A health stop or a signal ends the run with the state reached written; the outcome
    says which (the caller decides the exit status)."""
    from . import checkpoint, kernels, output
    spec = model.scene.output
    every = spec.every
    history = (output.HistoryWriter(out / "history.csv", _kept_through(model, every) if resumed else None,
                                    probes=probes, stepping=model.stepper is not None)
               if spec.history else None)
    series = None
    if spec.series_every is not None:
        from .series import SeriesWriter
        series = SeriesWriter(out, model, _kept_through(model, spec.series_every) if resumed else None)
    checkpoints = out / "checkpoints"
    first_step = model.step_count          # a resumed run's wall time covers its steps from here
    signals = StopOnSignals(active=handle_signals)
    stop = signalled = None

    def save_checkpoint(m):
        log = getattr(progress, "log_path", None)       # (a resume goes on writing it)
        checkpoint.save(m, checkpoints, probes, keep=keep, extra={"scene_path": str(scene_path),
                                                                  "log_json": None if log is None else str(Path(log).resolve()),
                                                                  "log_every": None if log is None else progress.every,
                                                                  "checkpoint_every": checkpoint_every, "keep": keep})

    def after_step(m):
        last = m.finished
        if probes is not None:
            probes(m)                  # before the history, which reads its last sample
        if history and (m.on_grid(every) or last):
            history.write(m)
        if series and (m.on_grid(spec.series_every) or last):
            series.write(m)
        if checkpoint_every and m.step_count % checkpoint_every == 0:
            save_checkpoint(m)
        if progress is not None:
            progress.step(m)
        if not last:                   # (a signal in the last step: the run ends as it would)
            signals.check(m)

    t0 = time.perf_counter()
    with kernels.CompileTime() as compiling:     # (in the wall time, not in the time per step)
        try:
            if not resumed:
                # the scene of the run from its start: a run killed before its end says
                # what ran, and ``ddaframe resume`` refuses another run's checkpoint by it
                output.write_json(out / "scene.resolved.json", model.scene.raw)
                if history:
                    history.write(model)
                if series:
                    series.write(model)
            if progress is not None:
                progress.start(model)
            try:
                with signals:
                    model.run(callback=after_step)     # to the end (or the step cap)
            except HealthStop as exc:      # the model is at the last good state: write it below
                stop = exc
                if history and not model.on_grid(every):
                    history.write(model)   # the history ends at the step the outputs hold
            except Signalled as exc:       # at the end of a step: write the state reached below
                signalled = exc
                if history and not model.on_grid(every):
                    history.write(model)   # the history ends at the step the outputs hold
                if series:
                    series.write(model)
                save_checkpoint(model)
        finally:
            wall = time.perf_counter() - t0
            if history:
                history.close()
    if stop is not None and series:
        series.write(model)            # the last good state, as the final files hold it
    if spec.final_state:
        output.write_final_state(model, out / "final_state.csv")
        output.write_contacts(model, out / "contacts.csv")
    output.write_json(out / "scene.resolved.json", model.scene.raw)
    steps, taken = model.step_count, model.step_count - first_step
    summary = {"scene": str(scene_path), "discs": model.state.count,
               "steps": steps, "time": model.time, "wall_s": wall, "compile_s": compiling.seconds,
               "s_per_step": (wall - compiling.seconds) / taken if taken else None,
               "resumed_from_step": first_step if resumed else None, "terms": model.active_terms,
               "stepping": model.stepper.counts() if model.stepper is not None else None,
               "phases_s": dict(model.times.seconds), "kernels": kernels.name(), "threads": kernels.threads(),
               "solver": model.scene.solver.name, "energy": model.energy(),
               "unsettled_steps": model.unsettled_steps, "stopped": None,
               "probes": probes.values() if probes is not None else {}}
    if stop is not None:
        summary["stopped"] = {"message": str(stop), "step": stop.step, "check": stop.check,
                              "value": stop.value, "limit": stop.limit, "discs": list(stop.discs)}
    if signalled is not None:
        summary["stopped"] = {"message": str(signalled), "step": signalled.step, "signal": signalled.name}
    output.write_json(out / "summary.json", summary)
    outcome = RunOutcome(summary, wall, stop, signalled)
    if progress is not None:
        ended = stop or signalled
        progress.close(model, outcome.status, None if ended is None else str(ended))
    log = getattr(progress, "log_path", None)
    output.write_manifest(out, finished=outcome.status == "finished",
                          stopped=None if outcome.status == "finished" else str(stop or signalled),
                          also=() if log is None else (log,), input_files=model.scene.input_files)
    return outcome
