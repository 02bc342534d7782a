#!/usr/bin/python3
"""The messages of the configuration check (study/scripts/config_problems.py) against the real schema
(study/config.schema.yaml, the source of the rules) on edited copies of the real study/config.yaml.

tests/pipeline/bad_config.sh checks the messages through Snakemake, but only for what a --config or --configfile
merge can do to the file: add or change a key. A missing required key (a key deleted from study/config.yaml, or a
profile of one's own that leaves one out) cannot be made that way, so its message is checked here; so is how
ConfigSources tells which layer (study/config.yaml, a --configfile, a --config KEY=VALUE) gave a value, on layers
and on a stand-in for Snakemake's workflow object, whose merge is Snakemake's own.
"""
import copy
import os
import sys
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
STUDY = os.path.join(HERE, "..", "..", "study")
sys.path.insert(0, os.path.join(STUDY, "scripts"))
from config_problems import ConfigSources, given_path, schema_problems, workflow_sources  # noqa: E402

SCHEMA = os.path.join(STUDY, "config.schema.yaml")
with open(os.path.join(STUDY, "config.yaml")) as f:
    CONFIG = yaml.safe_load(f)


def problems(edit):
    config = copy.deepcopy(CONFIG)
    edit(config)
    return schema_problems(config, SCHEMA)


class ConfigProblems(unittest.TestCase):
    def test_the_study_configuration_has_none(self):
        self.assertEqual(schema_problems(CONFIG, SCHEMA), [])

    def test_missing_top_level_key(self):
        # seeds is in the schema's top-level required list
        self.assertEqual(problems(lambda c: c.pop("seeds")),
                         ["study/config.yaml: seeds is missing; expected it (a required key)"])

    def test_missing_key_of_a_profile(self):
        # a profile of one's own without repeats (required of every profile), named by its key path
        def edit(c):
            c["profiles"]["mine"] = copy.deepcopy(c["profiles"]["ci"])
            del c["profiles"]["mine"]["repeats"]
        self.assertEqual(problems(edit),
                         ["study/config.yaml: profiles.mine.repeats is missing; expected it (a required key)"])

    def test_missing_key_of_a_trade_profile(self):
        self.assertEqual(problems(lambda c: c["trade"]["profiles"]["ci"].pop("knobs")),
                         ["study/config.yaml: trade.profiles.ci.knobs is missing; expected it (a required key)"])

    def test_every_missing_key_on_its_own_line(self):
        # two keys left out of one mapping: one line each, as every other problem is, and each once (jsonschema
        # reports each missing key as an error of its own)
        def edit(c):
            del c["threads_per_run"]
            del c["seeds"]
        self.assertEqual(problems(edit),
                         ["study/config.yaml: seeds is missing; expected it (a required key)",
                          "study/config.yaml: threads_per_run is missing; expected it (a required key)"])

    def test_every_unknown_key_on_its_own_line(self):
        # two keys the schema does not know in one mapping (one jsonschema error for both): a line each, each with
        # the file's name, and one in another mapping
        def edit(c):
            c["colour"] = "blue"
            c["flavour"] = 2
            c["profiles"]["ci"]["flavour"] = 1
        lines = problems(edit)
        self.assertEqual(len(lines), 3, lines)
        for line, key in zip(lines[:2], ("colour", "flavour")):
            self.assertRegex(line, rf"^study/config.yaml: {key} is not a key of the configuration; expected one of "
                                   r"build_dir, [a-z_, ]*, trade$")
        self.assertRegex(lines[2], r"^study/config.yaml: profiles.ci.flavour is not a key of the configuration; "
                                   r"expected one of base_diameter_d, [a-z_, ]*$")

    def test_a_misspelt_key_names_the_nearest_one(self):
        # profiles.ci.fill_heigth_d listed the profile's keys only; the nearest is named, as dem's scene reader does,
        # and a key near none (flavour, above) gets no guess
        def edit(c):
            c["profiles"]["ci"]["fill_heigth_d"] = 20
        lines = problems(edit)
        self.assertEqual(len(lines), 1, lines)
        self.assertRegex(lines[0], r"^study/config.yaml: profiles.ci.fill_heigth_d is not a key of the configuration; "
                                   r"expected one of base_diameter_d, [a-z_, ]* \(did you mean 'fill_height_d'\?\)$")

    def test_missing_and_wrong_together(self):
        # a missing key does not hide another problem, and each names its own key
        def edit(c):
            del c["profiles"]["ci"]["batches"]
            c["threads_per_run"] = 0
        self.assertEqual(sorted(problems(edit)),
                         ["study/config.yaml: profiles.ci.batches is missing; expected it (a required key)",
                          "study/config.yaml: threads_per_run is 0; expected a value at least 1"])

    def test_number_read_as_text(self):
        # PyYAML (YAML 1.1) reads 1e0 as a string: the message says how to write the number
        self.assertEqual(problems(lambda c: c["profiles"]["ci"].update(settle_max_time_s="1e0")),
                         ["study/config.yaml: profiles.ci.settle_max_time_s: YAML reads 1e0 as a string, not a number "
                          "(with an exponent, YAML 1.1 needs a dot and a signed exponent): write 1.0e+0"])

    def test_a_quoted_number(self):
        # "0.5" quoted in the file, or 3 inside a --config mapping (Snakemake reads its values with YAML's
        # BaseLoader: all text): YAML would read either as a number unquoted, so the advice is to unquote it. The
        # message said "YAML reads 0.5 as a string, not a number: write 0.5" and, for an integer, "write 3.0".
        self.assertEqual(problems(lambda c: c["profiles"]["ci"].update(frictions=[0.3, "0.5"])),
                         ["study/config.yaml: profiles.ci.frictions[1] is '0.5', text, not a number (quoted in the file, "
                          "or given inside a --config mapping, whose values Snakemake passes as text); expected a "
                          "number: write 0.5 unquoted in a YAML file (--configfile)"])
        [message] = problems(lambda c: c["profiles"]["ci"].update(repeats="3"))
        self.assertIn("profiles.ci.repeats is '3', text, not a number", message)
        self.assertIn("expected an integer: write 3 unquoted", message)
        self.assertNotIn("3.0", message)

    def test_a_number_where_a_string_is_expected(self):
        # what Snakemake's --config source_version=9702963e0848 gives (a float, inf): the message says to quote it
        [message] = problems(lambda c: c.update(source_version=float("inf")))
        self.assertTrue(message.startswith(
            "study/config.yaml: source_version is inf; expected a string (on the command line, --config "
            "source_version=V is read as a number where V looks like one: quote it, source_version=\"'V'\")"),
            message)

    def test_a_whole_float_where_an_integer_is_expected(self):
        # jsonschema's "integer" takes 2.0 (JSON has one number type), but the study does not: repeats: 2.0 slices
        # the seeds (a TypeError traceback, "slice indices must be integers"), batches: 6.0 reached dem check as
        # "got '6.0'" under the words "profiles.ci.batches: 6", and --config threads_per_run=2.0 (a float on the
        # command line) was let through. Refused with the number as written and the integer to write instead.
        self.assertEqual(problems(lambda c: c["profiles"]["ci"].update(repeats=2.0)),
                         ["study/config.yaml: profiles.ci.repeats is 2.0, a number with a decimal point; expected an "
                          "integer: write 2"])
        self.assertEqual(problems(lambda c: c.update(seeds=[11, 12.0])),
                         ["study/config.yaml: seeds[1] is 12.0, a number with a decimal point; expected an integer: "
                          "write 12"])
        [message] = problems(lambda c: c["trade"]["profiles"]["ci"]["knobs"].update(repeats=[1.0]))
        self.assertEqual(message, "study/config.yaml: trade.profiles.ci.knobs.repeats[0] is 1.0, a number with a "
                                  "decimal point; expected an integer: write 1")
        # a fraction is not an integer either, and still says so without advice
        self.assertEqual(problems(lambda c: c["profiles"]["ci"].update(repeats=2.5)),
                         ["study/config.yaml: profiles.ci.repeats is 2.5; expected an integer"])

    def test_too_few_batches_for_the_bottom_fit(self):
        # The bottom stress is fitted over the batches, one point each, and janssen-fit fits no curve of fewer than
        # its --min-points: the refusal says why 5, not only "expected a value at least 5".
        [message] = problems(lambda c: c["profiles"]["ci"].update(batches=4))
        self.assertEqual(message, "study/config.yaml: profiles.ci.batches is 4; expected a value at least 5 (one point "
                                  "a batch in the fit of the bottom stress against the fill height: at least "
                                  "janssen-fit's --min-points (5, default_min_points in src/fit/case_analysis.hpp))")

    def test_batch_minimum_is_the_fitters(self):
        # The schema's minimum is a copy of the fitter's constant (YAML cannot read the header): the two must agree, or
        # the schema lets through a case the fitter refuses after every run (or refuses one it could fit).
        import re
        with open(os.path.join(HERE, "..", "..", "src", "fit", "case_analysis.hpp")) as f:
            fitter = int(re.search(r"inline constexpr std::size_t default_min_points = (\d+);", f.read()).group(1))
        with open(SCHEMA) as f:
            schema = yaml.safe_load(f)
        profile = schema["properties"]["profiles"]["additionalProperties"]["properties"]
        trade = schema["properties"]["trade"]["properties"]["profiles"]["additionalProperties"]["properties"]
        for where, rule in (("profiles batches", profile["batches"]), ("profiles deep_batches", profile["deep_batches"]),
                            ("trade batches", trade["batches"])):
            self.assertEqual(rule["minimum"], fitter, where)
            self.assertIn(f"--min-points ({fitter},", rule["description"], where)

    def test_a_single_diameter_or_friction_says_why_two(self):
        # "expected at least 2" alone left a user who wanted one friction to guess why.
        self.assertEqual(problems(lambda c: c["profiles"]["ci"].update(frictions=[0.3])),
                         ["study/config.yaml: profiles.ci.frictions is [0.3], 1 entry; expected at least 2 (the "
                          "friction series, the base friction among them, two cases at least, each mu once: the trends "
                          "against 1/mu_w are straight lines through them (docs/fit.md, Trends))"])
        [message] = problems(lambda c: c["profiles"]["ci"].update(diameters_d=[6]))
        self.assertTrue(message.endswith("expected at least 2 (the diameter series, two cases at least, each D once: the "
                                         "trends against D are straight lines through them (docs/fit.md, Trends))"),
                        message)
    def test_a_key_without_a_value(self):
        # "deep_particles:" with nothing after it is YAML's null, which Python prints as None: the message said
        # "profiles.ci.deep_particles is None", a word the file does not have.
        self.assertEqual(problems(lambda c: c["profiles"]["ci"].update(deep_particles=None)),
                         ["study/config.yaml: profiles.ci.deep_particles is empty (the key is given without a value, "
                          "YAML's null); expected an integer"])


class Sources(unittest.TestCase):
    """ConfigSources: the front of a refusal names the layer that gave the value (Snakemake's merge: a mapping key
    by key, anything else whole, the later layer on top)."""
    LAYERS = [("study/config.yaml", {"threads_per_run": 2, "seeds": [11, 12],
                                     "profiles": {"ci": {"repeats": 2, "frictions": [0.3, 0.5]}}}, True),
              ("my.yaml", {"profiles": {"ci": {"frictions": [0, 0.5]}}}, True),
              ("--config profiles={ci: {repeats: 3}}", {"profiles": {"ci": {"repeats": "3"}}}, False)]

    def test_a_leaf_is_the_topmost_layers_that_sets_it(self):
        sources = ConfigSources(self.LAYERS)
        self.assertEqual(sources.of("profiles.ci.repeats"), "--config profiles={ci: {repeats: 3}}")
        self.assertEqual(sources.of("threads_per_run"), "study/config.yaml")
        # the --config mapping sets another key of profiles.ci: the frictions stay my.yaml's
        self.assertEqual(sources.of("profiles.ci.frictions"), "my.yaml")

    def test_an_element_of_a_list_is_the_layer_that_gave_the_list(self):
        # my.yaml's list replaced study/config.yaml's whole (Snakemake merges no list element by element)
        self.assertEqual(ConfigSources(self.LAYERS).of(("profiles", "ci", "frictions", 0)), "my.yaml")
        self.assertEqual(ConfigSources(self.LAYERS).of("profiles.ci.frictions[1]"), "my.yaml")
        self.assertEqual(ConfigSources(self.LAYERS).of("seeds[0]"), "study/config.yaml")

    def test_a_mapping_is_every_layer_that_gives_some_of_it(self):
        self.assertEqual(ConfigSources(self.LAYERS).of("profiles.ci"),
                         "study/config.yaml and my.yaml and --config profiles={ci: {repeats: 3}}")
        # down to a layer that replaced it whole: below that nothing of the lower layers is left
        layers = self.LAYERS + [("--config profiles=none", {"profiles": "none"}, False)]
        self.assertEqual(ConfigSources(layers).of("profiles.ci.repeats"), "--config profiles=none")

    def test_a_key_no_layer_gives_names_the_files_read(self):
        sources = ConfigSources(self.LAYERS)
        self.assertEqual(sources.of("profiles.ci.batches"), "study/config.yaml, my.yaml")
        self.assertEqual(sources.missing(), "study/config.yaml, my.yaml: ")

    def test_a_refusal_about_keys_of_two_sources_names_each(self):
        sources = ConfigSources(self.LAYERS)
        self.assertEqual(sources.prefix("profiles.ci.repeats", "seeds"),
                         "--config profiles={ci: {repeats: 3}} (profiles.ci.repeats), study/config.yaml (seeds): ")
        self.assertEqual(sources.prefix("seeds", "threads_per_run"), "study/config.yaml: ")

    def test_the_schemas_refusals_name_the_source(self):
        config = copy.deepcopy(CONFIG)
        config["profiles"]["ci"]["frictions"] = [0, 0.5]
        layers = [("study/config.yaml", CONFIG, True), ("my.yaml", {"profiles": {"ci": {"frictions": [0, 0.5]}}}, True)]
        self.assertEqual(schema_problems(config, SCHEMA, ConfigSources(layers)),
                         ["my.yaml: profiles.ci.frictions[0] is 0; expected a value above 0"])
        # a key in no layer (a required key the files leave out): the files read
        config = copy.deepcopy(CONFIG)
        del config["seeds"]
        base = {k: v for k, v in CONFIG.items() if k != "seeds"}
        layers = [("study/config.yaml", base, True), ("my.yaml", {}, True), ("--config profile=ci", {"profile": "ci"}, False)]
        self.assertEqual(schema_problems(config, SCHEMA, ConfigSources(layers)),
                         ["study/config.yaml, my.yaml: seeds is missing; expected it (a required key)"])
        # a key the schema does not know: the layer that added it
        config = copy.deepcopy(CONFIG)
        config["colour"] = "blue"
        layers = [("study/config.yaml", CONFIG, True), ("--config colour=blue", {"colour": "blue"}, False)]
        [line] = schema_problems(config, SCHEMA, ConfigSources(layers))
        self.assertTrue(line.startswith("--config colour=blue: colour is not a key of the configuration"), line)


class WorkflowSources(unittest.TestCase):
    """workflow_sources reads the layers again from what Snakemake 7's workflow keeps (configfiles,
    overwrite_configfiles, config_args) with Snakemake's own readers; a stand-in workflow here."""

    def setUp(self):
        import tempfile
        self.dir = tempfile.mkdtemp()
        self.study = os.path.join(self.dir, "study.yaml")
        self.mine = os.path.join(self.dir, "mine.yaml")
        with open(self.study, "w") as f:
            f.write("threads_per_run: 2\nprofiles:\n  ci:\n    repeats: 2\n    frictions: [0.3, 0.5]\n")
        with open(self.mine, "w") as f:
            f.write("profiles:\n  ci:\n    frictions: [0, 0.5]\n")

    def tearDown(self):
        import shutil
        shutil.rmtree(self.dir)

    def workflow(self, config_args):
        import types
        # Snakemake keeps the --configfile paths absolute, first in configfiles, then the Snakefile's configfile:
        return types.SimpleNamespace(configfiles=[self.mine, self.study], overwrite_configfiles=[self.mine],
                                     config_args=config_args)

    def test_each_layer_named(self):
        config = {"threads_per_run": 0, "profiles": {"ci": {"repeats": "3", "frictions": [0, 0.5]}}}
        sources = workflow_sources(self.workflow(["threads_per_run=0", "profiles={ci: {repeats: 3}}"]), config)
        self.assertEqual(sources.of("threads_per_run"), "--config threads_per_run=0")
        self.assertEqual(sources.of("profiles.ci.repeats"), "--config profiles={ci: {repeats: 3}}")
        self.assertEqual(sources.of("profiles.ci.frictions[0]"), given_path(self.mine))
        self.assertEqual(sources.missing(), f"{self.study}, {given_path(self.mine)}: ")

    def test_a_merge_that_is_not_the_configuration_names_every_layer(self):
        # (another Snakemake that merges otherwise): no layer is blamed for a value it may not have given
        config = {"threads_per_run": 5, "profiles": {"ci": {"repeats": 2, "frictions": [0, 0.5]}}}
        sources = workflow_sources(self.workflow(["threads_per_run=0"]), config)
        self.assertEqual(sources.prefix("threads_per_run"),
                         f"the configuration ({self.study}, {given_path(self.mine)}, --config threads_per_run=0): ")

    def test_a_configfile_as_the_command_line_gave_it(self):
        here = os.getcwd()
        try:
            os.chdir(self.dir)
            self.assertEqual(given_path(self.mine, ["--configfile", "./mine.yaml"]), "./mine.yaml")
            self.assertEqual(given_path(self.mine, ["--configfile=mine.yaml"]), "mine.yaml")
            self.assertEqual(given_path(self.mine, []), "mine.yaml")  # not on the command line: relative to here
            os.mkdir("elsewhere")
            os.chdir("elsewhere")
            self.assertEqual(given_path(self.mine, []), self.mine)  # not below here: the absolute path
        finally:
            os.chdir(here)


class ConfigDocumented(unittest.TestCase):
    def test_every_profile_key_is_named_in_the_readme(self):
        # The README's "Changing the study" names the keys a user edits: deep_batches, deep_particles, base_diameter_d,
        # description and threads_per_run were keys of the schema that it did not name.
        with open(os.path.join(HERE, "..", "..", "README.md"), encoding="utf-8") as f:
            readme = f.read()
        start = readme.index("**Changing the study.**")
        paragraph = readme[start:readme.index("\n\n", start)]
        with open(SCHEMA) as f:
            schema = yaml.safe_load(f)
        profile = schema["properties"]["profiles"]["additionalProperties"]["properties"]
        top = [k for k in schema["properties"] if k not in ("profile", "profiles", "trade", "results_dir", "build_dir",
                                                             "source_version")]  # the last three: README's programs part
        missing = [k for k in list(profile) + top if f"`{k}`" not in paragraph]
        self.assertEqual(missing, [], "keys of study/config.schema.yaml that README.md's 'Changing the study' does not name")


if __name__ == "__main__":
    unittest.main()
