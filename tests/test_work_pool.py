"""The bounded pools refuse work they cannot start soon, and say when to come back."""

from __future__ import annotations

import asyncio
import threading

import pytest

from seeask.app.work_pool import Overloaded, WorkPool


def test_a_full_pool_refuses_and_a_job_that_waited_too_long_is_dropped():
    pool = WorkPool("test", workers=1, queue=1, max_wait_s=0.05)
    gate, ran = threading.Event(), []

    def held():
        assert gate.wait(30)
        return "first"

    async def scenario():
        first = asyncio.ensure_future(pool.run(held))
        await asyncio.sleep(0.05)
        second = asyncio.ensure_future(pool.run(ran.append, "second"))  # queued behind the held one
        await asyncio.sleep(0.05)
        with pytest.raises(Overloaded, match=r"test: 1 running, 1 waiting") as refused:
            await pool.run(ran.append, "third")  # no room at all
        assert refused.value.retry_after_s >= 1
        await asyncio.sleep(0.1)  # the queued job now has waited longer than max_wait_s
        gate.set()
        assert await first == "first"
        with pytest.raises(Overloaded, match=r"waited \d+ s for a worker"):
            await second
        assert await pool.run(ran.append, "later") is None  # room again once the backlog is gone

    asyncio.run(scenario())
    assert ran == ["later"]  # neither the refused nor the stale job ever ran


def test_pool_sizes_come_from_the_environment(monkeypatch):
    from seeask.app.work_pool import pools_from_env

    monkeypatch.setenv("SEEASK_DIALOGUE_WORKERS", "2")
    monkeypatch.setenv("SEEASK_DIALOGUE_QUEUE", "5")
    perception, dialogue = pools_from_env()
    assert (perception.workers, dialogue.workers, dialogue.queue) == (1, 2, 5)
    monkeypatch.setenv("SEEASK_PERCEPTION_QUEUE", "many")
    with pytest.raises(ValueError, match=r"\$SEEASK_PERCEPTION_QUEUE must be a whole number, got 'many'"):
        pools_from_env()
