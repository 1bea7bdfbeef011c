"""Choose where a run's evaluations go: the local process pool or a Dask cluster.

Dask is an optional extra, so it is imported only when the dask backend is
asked for; the default install never needs it.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from typing import Any, Protocol

from dogbot.errors import DogbotError
from dogbot.evolve.pool import LocalPool
from dogbot.evolve.scoring import Evaluation
from dogbot.experiment import Experiment


class Evaluator(Protocol):
    """What Evolution needs of an evaluator; LocalPool and DaskPool both give it.
    ``evaluate`` scores in ``experiment`` when given (a maze family's generation),
    else in the experiment the evaluator was made for."""

    def evaluate(
        self, keys: Sequence[Hashable], seeds: Sequence[int], experiment: Experiment | None = None
    ) -> list[Evaluation]: ...

    def close(self) -> None: ...

    def __enter__(self) -> "Evaluator": ...

    def __exit__(self, *exc: object) -> None: ...


def make_evaluator(
    experiment: Experiment,
    workers: int | None,
    backend: str | None = None,
    address: str | None = None,
) -> Evaluator:
    """The evaluator for ``backend``, by default the config's ``evaluation.backend``,
    or dask when an ``address`` is given (--scheduler means "use this cluster").
    ``address`` overrides ``evaluation.address``; ``workers`` applies to the local
    pool only, since a cluster's size is set by its workers."""
    settings = experiment.config.evaluation
    backend = backend or ("dask" if address else settings.backend)
    if backend == "local":
        return LocalPool(experiment, workers)
    if backend != "dask":
        raise DogbotError(f"unknown evaluation backend {backend!r} (local or dask)", key="evaluation.backend")
    if experiment.score is not None:
        raise DogbotError("a custom fitness runs in the local pool only (a Dask worker cannot import it)",
                          key="evaluation.backend")
    address = address or settings.address
    if not address:
        raise DogbotError("the dask backend needs a scheduler address (or --scheduler)", key="evaluation.address")
    check_scheduler_address(address, key="evaluation.backend")
    from dogbot.evolve.dask_backend import DaskPool

    return DaskPool(experiment, address)


NEEDS_DASK = "the dask backend needs Dask: pip install -e '.[cluster]' (from a wheel: 'dogbot[cluster]')"


def check_scheduler_address(address: str, key: str | None = None) -> None:
    """Refuse a missing Dask or a malformed address before any Client is made.

    A Client whose constructor fails on a bad address is left half started:
    its ``__del__`` then waits 20 s and prints a TimeoutError traceback.
    """
    try:
        from distributed.comm import get_address_host_port
    except ImportError as error:
        if (error.name or "").split(".")[0] not in ("dask", "distributed"):
            raise
        raise DogbotError(NEEDS_DASK, key=key) from None
    try:
        get_address_host_port(address)
    except ValueError as error:
        raise DogbotError(f"not a Dask scheduler address ({error}); expected e.g. tcp://10.0.0.5:8786",
                          source=address) from None


def connect_scheduler(address: str, timeout: float) -> Any:
    """A client of the Dask scheduler at ``address`` with at least one worker, or one
    DogbotError line: a missing Dask, a malformed address, no answer, no workers."""
    check_scheduler_address(address)
    from distributed import Client

    try:
        client = Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError) as error:
        # A timeout says it all; anything else (a TLS failure, say) is worth showing.
        reason = "" if str(error).startswith("Timed out") else f" ({error})"
        raise DogbotError(f"cannot reach the Dask scheduler within {timeout:g} s{reason}", source=address) from None
    try:
        client.wait_for_workers(1, timeout=timeout)
    except (OSError, TimeoutError):
        client.close()
        raise DogbotError(f"the Dask scheduler has no workers after {timeout:g} s", source=address) from None
    return client
