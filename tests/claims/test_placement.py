"""Each result of paper/paper.tex is stated once, where it belongs (session 29's referee read): the abstract and the
Conclusions state it in one short clause, the Results section states it with its numbers, the Discussion refers
back to that section and adds the interpretation. The paper record had the overshoot sentence verbatim in the
abstract, the Discussion and the Conclusions, the base case's fraction of wall contacts at the Coulomb limit six
times, and Section 3.5 listing all ten intercepts that Table 4 gives.

The prose is generated from macros, so where a result is stated is where its macro is typed: these tests split the
template into its parts (the abstract, each section and subsection, named by its \\label where it has one) and
check the parts each result's macro stands in. The generated sentences' own content (short in the abstract, the
intercepts summed up, not listed) is tested beside their generators (test_claims.py, test_paper_numbers.py)."""
import os
import re
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
PAPER = os.path.join(HERE, "..", "..", "paper", "paper.tex")

# macro: the parts of the paper where it may stand, each once. "abstract" and "Conclusions" take the short form.
PLACES = {
    # the overshoot: the abstract's and the Conclusions' short sentence, the single-batch ratio with its batch in
    # the bottom-stress section, the repeat-level counts with their largest ratios in the apparent-mass section
    "OvershootSentence": {"abstract", "Conclusions"},
    "OvershootMax": {"sec:bottom"},
    "ClaimOvershootCountsText": {"sec:apparent"},
    # the intercepts of the scaling lines: summed up in their section; the values are Table 4's
    "ClaimProportionalSentence": {"sec:saturation"},
    # the wall: mobilisation, Coulomb fraction and the three k in their section (the Coulomb fraction also in the
    # abstract's clause on k)
    "BaseCoulombFractionPM": {"abstract", "sec:mobilisation"},
    "BaseMobilisationPM": {"sec:mobilisation"},
    "BaseKFromBottomFitPM": {"sec:mobilisation"},
    "BaseKWallMeasuredPM": {"sec:mobilisation"},
    "BaseKFromWallShearPM": {"sec:mobilisation"},
    "ThreeKConclusionSentence": {"Conclusions"},
    "LandryWallClause": {"Discussion"},
    # the saturation estimates: the Results' sentence, the abstract's clause
    "BaseSatEstimatesSentence": {"sec:bottom"},
    "BaseSatEstimatesClause": {"abstract"},
    # bottom against internal stress
    "BottomInternalMedianDiff": {"abstract", "sec:bottom-internal"},
    "BottomInternalMaxDiff": {"sec:bottom-internal"},
    "AgreementConclusionSentence": {"Conclusions"},
    # the floor's share of the weight
    "FinalWeightFractionLarge": {"abstract", "sec:bottom", "Conclusions"},
    "FinalWeightFractionSmall": {"abstract", "sec:bottom"},
}


def parts(tex):
    """{part name: its text} of a paper template: "abstract", then each \\section and \\subsection up to the next,
    named by the \\label that follows its heading, else by its title. Comments are dropped."""
    tex = re.sub(r"(?<!\\)%[^\n]*", "", tex)
    out = {}
    a, b = tex.index(r"\begin{abstract}"), tex.index(r"\end{abstract}")
    out["abstract"] = tex[a:b]
    heads = list(re.finditer(r"\\(?:sub)?section\*?\{((?:[^{}]|\{[^{}]*\})*)\}(\\label\{([^}]*)\})?", tex))
    for i, h in enumerate(heads):
        end = heads[i + 1].start() if i + 1 < len(heads) else len(tex)
        name = h.group(3) or h.group(1)
        out[name] = out.get(name, "") + tex[h.end():end]
    return out


def uses(text, macro):
    """How often \\macro (not a longer name that begins with it) is typed in `text`."""
    return len(re.findall(r"\\" + macro + r"(?![A-Za-z])", text))


def placement(tex, macro):
    """{part: count} of the parts where \\macro stands."""
    return {name: n for name, body in parts(tex).items() if (n := uses(body, macro))}


class Placement(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(PAPER) as f:
            cls.tex = f.read()
        cls.parts = parts(cls.tex)

    def test_the_parts_are_found(self):
        for name in ("abstract", "Introduction", "Results", "sec:bottom", "sec:apparent", "sec:bottom-internal",
                     "sec:saturation", "sec:mobilisation", "Discussion", "Conclusions"):
            self.assertIn(name, self.parts)

    def test_each_result_stands_once_where_it_belongs(self):
        for macro, where in PLACES.items():
            with self.subTest(macro=macro):
                self.assertEqual(placement(self.tex, macro), {part: 1 for part in where})

    def test_the_discussion_and_conclusions_quote_no_measured_value(self):
        # A value +- error (the ...PM macros) is a Results number: the Discussion refers to its section, the
        # Conclusions state the result in words (the base case's clauses such as \BaseLambdaConclusion excepted:
        # they are the short clause, and generated).
        for part in ("Discussion", "Conclusions"):
            with self.subTest(part=part):
                self.assertEqual(re.findall(r"\\[A-Za-z]+PM(?![A-Za-z])", self.parts[part]), [])

    def test_the_discussion_refers_back_to_the_results(self):
        refs = set(re.findall(r"\\ref\{(sec:[^}]*)\}", self.parts["Discussion"]))
        self.assertTrue({"sec:bottom", "sec:apparent", "sec:bottom-internal", "sec:mobilisation"} <= refs, refs)


class PlacementRules(unittest.TestCase):
    """The checks above fail on the template the referee read: the placement it had, rebuilt in miniature."""
    OLD = (r"\begin{abstract} A. \OvershootSentence{} B \BaseCoulombFractionPM{}. \end{abstract}"
           r"\section{Results}\subsection{Bottom}\label{sec:bottom} \OvershootMax{}."
           r"\subsection{Wall}\label{sec:mobilisation} \BaseCoulombFractionPM{} \BaseMobilisationPM{}."
           r"\section{Discussion} \OvershootSentence{} \BaseCoulombFractionPM{} \BaseMobilisationPM."
           r"\section{Conclusions} \OvershootSentence{} \BaseCoulombFractionPM{}.")

    def test_the_old_placement_is_caught(self):
        self.assertEqual(placement(self.OLD, "OvershootSentence"), {"abstract": 1, "Discussion": 1, "Conclusions": 1})
        self.assertNotEqual(placement(self.OLD, "OvershootSentence"), {p: 1 for p in PLACES["OvershootSentence"]})
        self.assertEqual(placement(self.OLD, "BaseCoulombFractionPM"),
                         {"abstract": 1, "sec:mobilisation": 1, "Discussion": 1, "Conclusions": 1})
        self.assertEqual(re.findall(r"\\[A-Za-z]+PM(?![A-Za-z])", parts(self.OLD)["Discussion"]),
                         [r"\BaseCoulombFractionPM", r"\BaseMobilisationPM"])

    def test_a_longer_name_is_not_counted(self):
        self.assertEqual(uses(r"\OvershootMaxCase \OvershootMax{}", "OvershootMax"), 1)


if __name__ == "__main__":
    unittest.main()
