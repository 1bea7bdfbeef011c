"""A deterministic "kill it here" for end-to-end tests of stopped runs.

Python imports ``sitecustomize`` at start-up, so a test that puts this folder
on PYTHONPATH reaches every process of the command it starts, spawned workers
included. With ``DOGBOT_TEST_SIGNAL=<generation>:<signal>:<self|parent>`` the
process that saves a run's checkpoint for that generation (of a run that goes
on) then sends the signal to itself or to its parent. A test thus stops a run
at a chosen generation from inside, however fast or slow the machine is.
With ``validation`` in place of the generation, the process that starts a
pool of validation workers sends it once they are all running.

With ``DOGBOT_TEST_PIDS=<folder>`` every process writes an empty file named by
its pid there, so a test can wait until each of them has gone.
"""

import os

_pids = os.environ.get("DOGBOT_TEST_PIDS")
if _pids:
    open(os.path.join(_pids, str(os.getpid())), "w").close()

_spec = os.environ.get("DOGBOT_TEST_SIGNAL")
if _spec:
    import functools
    import signal

    _at, _name, _target = _spec.split(":")
    _parent = os.getppid()

    def _send() -> None:
        if _target == "self":
            os.kill(os.getpid(), getattr(signal, _name))
        elif os.getppid() == _parent:  # never the init process an orphan was handed to
            os.kill(_parent, getattr(signal, _name))
            if _name == "SIGKILL":
                # The parent's death reaches this worker a moment later (dogbot.lifeline);
                # until then it must not go on and save the next generation, or the run
                # is no longer stopped where the test stopped it. If that death never
                # comes, the test's survivors() finds this worker and kills it.
                import time

                time.sleep(30)

    if _at == "validation":
        from dogbot.evolve import validation

        _start_workers = validation.start_workers

        @functools.wraps(_start_workers)
        def _start_workers_then_signal(*args, **kwargs):  # type: ignore[no-untyped-def]
            pool = _start_workers(*args, **kwargs)
            _send()
            return pool

        validation.start_workers = _start_workers_then_signal
    else:
        from dogbot.evolve import runfolder

        _save = runfolder.RunFolder.save

        def _save_then_signal(self, state, config, maze):  # type: ignore[no-untyped-def]
            _save(self, state, config, maze)
            if state.generation == int(_at) and not state.finished:
                _send()

        runfolder.RunFolder.save = _save_then_signal
