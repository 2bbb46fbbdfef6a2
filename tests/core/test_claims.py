"""The results chapter's verdicts on the thesis's claims C1-C22 (mmlab.claims, ``mmlab claims``).

Every claim is listed once; each claim in the lab is measured by running its scenarios, and its verdict follows
the rule of mmlab.claims: a band that fails is "not reproduced", a "reproduced" claim's band holds and says what
the thesis says. The sources chapter's table (sources.html#claims-as-tests) names which claims are in the lab.
"""
import json
import re

import pytest

from mmlab import claims
from mmlab.cli import main

from conftest import ROOT, SCENARIOS, claim_runs

LABELS = ["C{}".format(n) for n in range(1, 23)]
# a change of verdict is a change of the results chapter: it should be made here on purpose
EXPECTED = {"C1": claims.PARTLY, "C2": claims.REPRODUCED, "C3": claims.REPRODUCED, "C4": claims.PARTLY,
            "C5": claims.NOT_YET, "C6": claims.PARTLY, "C7": claims.PARTLY, "C8": claims.REPRODUCED,
            "C9": claims.REPRODUCED, "C10": claims.PARTLY, "C11": claims.PARTLY, "C12": claims.REPRODUCED,
            "C13": claims.PARTLY, "C14": claims.REPRODUCED, "C15": claims.PARTLY, "C16": claims.PARTLY,
            "C17": claims.NOT_TESTABLE, "C18": claims.PARTLY, "C19": claims.REPRODUCED, "C20": claims.REPRODUCED,
            "C21": claims.REPRODUCED, "C22": claims.REPRODUCED}


@pytest.fixture(scope="module")
def runs():
    return claim_runs()


@pytest.fixture(scope="module")
def measured(runs):
    """Every measured claim's Measurement (its scenarios run once, in this module's runs)."""
    return dict((c.label, c.measure(runs)) for c in claims.CLAIMS if c.measure is not None)


def test_every_claim_is_listed_once_in_order():
    assert [c.label for c in claims.CLAIMS] == LABELS
    for c in claims.CLAIMS:
        assert c.thesis and c.test and c.scope
        assert claims.claim(c.label) is c
    with pytest.raises(KeyError, match="no claim 'C23'"):
        claims.claim("C23")


def test_the_claims_in_the_lab_are_those_of_the_sources_chapter():
    text = (ROOT / "pages" / "90-sources.md").read_text(encoding="utf-8")
    section = text[text.index("{#claims-as-tests}"):]
    section = section[:section.index("\n### ")]
    in_table = re.findall(r"^\| (C\d+) \|", section, re.M)
    missing = re.search(r"The numbers missing from the list \(([^)]*)\)", section).group(1).split(", ")
    assert sorted(in_table + missing, key=LABELS.index) == LABELS
    assert in_table == [c.label for c in claims.CLAIMS if c.in_the_lab]
    assert missing == [c.label for c in claims.CLAIMS if not c.in_the_lab]
    for c in claims.CLAIMS:
        assert c.in_the_lab or c.scope.startswith(claims.NOT_YET + ": ")


def test_each_claim_in_the_lab_has_a_measure():
    for c in claims.CLAIMS:
        if c.label == "C17":  # no comparison is shown: nothing to measure
            assert c.in_the_lab and c.measure is None
        else:
            assert callable(c.measure) == c.in_the_lab, c.label


def test_the_verdicts_follow_the_rule(measured):
    for c in claims.CLAIMS:
        m = measured.get(c.label)
        found = claims.verdict(c, m)
        assert found == EXPECTED[c.label], (c.label, found, m and m.failed)
        if m is not None:
            assert m.checks and m.text, c.label
        if found == claims.REPRODUCED:  # the band holds, and says what the thesis says
            assert m.holds and not c.claims_more and not m.short_of, c.label
        elif found == claims.PARTLY:  # it holds, but the thesis claims more, or it stops where the lab tried further
            assert m.holds and (c.claims_more or m.short_of), c.label
        elif found == claims.NOT_REPRODUCED:
            assert not m.holds
        elif found == claims.NOT_YET:
            assert not c.in_the_lab and m is None
        else:
            assert found == claims.NOT_TESTABLE and c.measure is None
    # C10 is partly by measurement: it holds for the pretrained CMAC on the circle, not where the lab also tried it
    assert not claims.BY_LABEL["C10"].claims_more and len(measured["C10"].short_of) == 2


def test_a_failing_band_is_not_reproduced_and_a_failing_limit_is_partly():
    def failing(runs):
        return claims.Measurement("1 mm", {}, [("below 1 cm", True), ("below 1 mm", False)])

    def limited(runs):
        return claims.Measurement("1 mm", {}, [("below 1 cm", True)], [("on the spiral", False)])

    bad = claims.Claim("C99", "it converges", "below 1 mm", measure=failing)
    row = claims.row(bad, failing(None))
    assert row["verdict"] == claims.NOT_REPRODUCED and row["note"] == "the band fails: below 1 mm"
    partly = claims.Claim("C99", "it converges", "below 1 cm", measure=limited)
    row = claims.row(partly, limited(None))
    assert row["verdict"] == claims.PARTLY and row["note"] == "it does not hold on the spiral"
    assert claims.verdict(claims.Claim("C99", "it converges", "below 1 cm", measure=failing),
                          claims.Measurement("", {}, [("below 1 cm", True)])) == claims.REPRODUCED


def test_the_cli_writes_every_field_and_a_line_per_claim(tmp_path, capsys, monkeypatch, runs, measured):
    monkeypatch.setattr(claims, "Runs", lambda folder: runs)  # the runs this module made: nothing runs twice
    out = tmp_path / "claims.json"
    assert main(["claims", "--scenarios", str(SCENARIOS), "--out", str(out)]) == 0
    data = json.loads(out.read_text(encoding="utf-8"))
    assert list(data) == ["claims"]
    rows = data["claims"]
    assert [r["label"] for r in rows] == LABELS
    for r in rows:
        assert sorted(r) == sorted(claims.FIELDS)
        assert all(isinstance(r[k], str) for k in claims.FIELDS)
        assert r["verdict"] == EXPECTED[r["label"]]
        assert r["thesis"] and r["test"]
        if r["label"] in measured:  # measured: numbers with units
            assert r["measured"] == measured[r["label"]].text
            assert re.search(r"\d", r["measured"]) and not re.search(r"\bnan\b|\binf\b", r["measured"])
        else:
            assert r["measured"] == "" and r["note"]
        if r["verdict"] in (claims.PARTLY, claims.NOT_REPRODUCED):
            assert r["note"], r["label"]  # why
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == len(LABELS)
    for number, (line, r) in enumerate(zip(lines, rows), 1):
        assert re.match(r"mmlab claims: \[{}/{}\] {}: {} \(\d+ ms\)$".format(number, len(LABELS), r["label"], r["verdict"]),
                        line), line
