"""The campaign's case records on the sweep engine, under the ensemble's protocol.

One function for the studies that run the load comparison's records (the load comparison itself
and the load-mechanisms study): under ``protocol = "rest"`` every record is one engine case
(:func:`~rotorbearing.campaign.load_comparison.load_comparison_case`); under ``"rundown"`` the
records are chained first (:func:`~rotorbearing.campaign.load_comparison.rundown_chains`), each
chain is one engine case (:func:`~rotorbearing.campaign.load_comparison.load_comparison_chain`:
resumable and cached per chain) and the outcomes are expanded back to one per record, so that
the caller reads the same per-case outcomes under either protocol.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["run_campaign_cases", "case_signals_path", "unjudged"]


def run_campaign_cases(records, out, ensemble, **engine_kwargs) -> list:
    """Run the campaign ``records`` into ``out`` under ``ensemble.protocol``.

    Parameters
    ----------
    records : list of dict
        :func:`~rotorbearing.campaign.load_comparison.campaign_records` (or records built on them).
    out : Path
        The study's folder (the engine writes ``out/cases/``).
    ensemble : EnsembleSettings
        Its ``protocol`` decides how the records run.
    **engine_kwargs
        Passed to :func:`rotorbearing.sweep.run_cases` (executor, workers, progress, ...).

    Returns
    -------
    list of CaseOutcome
        One per record, in the order of ``records``.
    """
    from rotorbearing.campaign.load_comparison import (
        expand_chains,
        load_comparison_case,
        load_comparison_chain,
        rundown_chains,
    )
    from rotorbearing.sweep import run_cases

    if ensemble.protocol == "rundown":
        chains = rundown_chains(records)
        return expand_chains(records, chains, run_cases(load_comparison_chain, chains, out, **engine_kwargs))
    return run_cases(load_comparison_case, records, out, **engine_kwargs)


def unjudged(outcomes) -> list:
    """The outcomes that give no judged result, with the reason: the engine failed (``o.ok`` false: an
    exception, a crash, no file), or it ran the case and the case is not judged by
    :attr:`CaseResult.success <rotorbearing.case.result.CaseResult.success>` (the model run or its
    constant-friction reference did not complete, e.g. a static solve that did not converge): the
    definition the case entries' ``completed`` count uses, so that ``failed`` here and there agree.
    One definition for every campaign study's "failed" count, message and exit status.

    Returns
    -------
    list of (str, str)
        ``(case_id, reason)`` in the order of ``outcomes``.
    """
    from rotorbearing.case import CaseResult

    out = []
    for o in outcomes:
        if not o.ok:
            out.append((o.case_id, f"failed: {str(o.error).splitlines()[0] if o.error else 'no result'}"))
        elif not o.summary:
            out.append((o.case_id, "failed: no result"))
        elif not CaseResult.from_dict(o.summary, where=f"case {o.case_id}").success:
            s = o.summary
            if s.get("status") != "success":
                out.append((o.case_id, f"model run {s.get('status')}: {s.get('message')}"))
            elif s.get("reference_status") not in (None, "success"):
                out.append((o.case_id, f"reference run {s.get('reference_status')}"))
            else:
                out.append((o.case_id, "not judged: no FIV metrics"))
    return out


def case_signals_path(out, record, protocol):
    """Where the engine leaves the signals of campaign case ``record`` under ``protocol``:
    ``out/cases/<case id>/signals.npz`` (one engine case per record) or
    ``out/cases/<chain id>/<case id>/signals.npz`` (a run-down chain,
    :func:`~rotorbearing.campaign.load_comparison.chain_id`); None when it does not exist. Never the
    other protocol's file: a folder run under both keeps both."""
    from rotorbearing.campaign.load_comparison import chain_id

    cases, cid = Path(out) / "cases", record["case_id"]
    path = (cases / chain_id(record) / cid if protocol == "rundown" else cases / cid) / "signals.npz"
    return path if path.exists() else None
