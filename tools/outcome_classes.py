"""The outcome classes, the passive-safe share and the fault detector's counts of docking
episodes, for the table scripts (docs/robustness.md, "Outcome classes and passive safety"):
from episodes.csv rows (every episode counted) and as table cells. Results written before these
columns give "-".
"""
import math

OUTCOME_CLASSES = ("docked", "safe_abort", "unsafe")


def classes_text(shares):
    """The outcome classes' shares as "docked / safe abort / unsafe" in percent (one decimal);
    "-" for results written before the classes."""
    if not shares:
        return "-"
    return " / ".join(f"{100.0 * shares[c]:.1f}" for c in OUTCOME_CLASSES)


def faults_text(detected, isolated):
    """Episodes with a fault detected / isolated; "-" for results written before the detector."""
    return "-" if detected is None else f"{detected} / {isolated}"


def outcome_columns(rows):
    """From episodes.csv rows: the outcome classes' shares, the passive-safe share's (mean, std)
    over the episodes that have one (std NaN for one), and the episodes with a fault detected and
    isolated. None for each when the rows predate the columns."""
    if not rows or "outcome_class" not in rows[0]:
        return None, None, None, None
    shares = {c: sum(r["outcome_class"] == c for r in rows) / len(rows) for c in OUTCOME_CLASSES}
    values = [float(r["passive_safe_share"]) for r in rows if r["passive_safe_share"] not in ("", "nan")]
    share = None
    if values:
        m = sum(values) / len(values)
        s = math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1)) if len(values) > 1 else float("nan")
        share = (m, s)
    detected = sum(r["fault_detected_s"] not in ("", "nan") for r in rows)
    isolated = sum(int(r["isolated_thruster"]) >= 0 for r in rows)
    return shares, share, detected, isolated
