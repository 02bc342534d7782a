"""The messages of the study's configuration check: every way the configuration (study/config.yaml, with any
--configfile and --config on top) breaks study/config.schema.yaml (the source of the rules: this module only words
them), one line each, naming the key path, the value and what the schema expects; and where each value came from
(ConfigSources), which begins every refusal of the configuration, here and in study/rules/common.smk. Read by
study/rules/common.smk when the workflow is parsed (not by a rule: an edit of it reruns nothing); importable
without Snakemake (tests/pipeline/test_config_problems.py)."""
import difflib
import math
import os
import re
import sys

import yaml


def number_like_strings(node, path=""):
    """Values that YAML read as text though they look like numbers (PyYAML reads YAML 1.1: 1e0 or 1.0e7, without
    a dot or without an exponent sign, are strings), as (key path, text, the number in the form YAML 1.1 reads)."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from number_like_strings(value, f"{path}.{key}" if path else str(key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from number_like_strings(value, f"{path}[{i}]")
    elif isinstance(node, str):
        try:
            if not math.isfinite(float(node)):
                return
        except ValueError:
            return
        mantissa, _, exponent = node.lower().partition("e")
        if "." not in mantissa:
            mantissa += ".0"
        if exponent and exponent[0] not in "+-":
            exponent = "+" + exponent
        yield path, node, mantissa + (f"e{exponent}" if exponent else "")


def reads_as_number(text):
    """Whether YAML (PyYAML's safe loader, which reads the study's files) reads the text, unquoted, as a number."""
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return False
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def shown(value):
    """A configuration value as the YAML file spells it: 6, 0.3, [6, 8], 'text'."""
    if value is None:  # "key:" with nothing after it: YAML's null, which Python would print as None
        return "empty (the key is given without a value, YAML's null)"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, list):
        return "[" + ", ".join("null" if v is None else shown(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {shown(v)}" for k, v in value.items()) + "}"
    return repr(value) if isinstance(value, str) else str(value)


def key_path(parts):
    """profiles.ci.diameters_d[0] from jsonschema's path ('profiles', 'ci', 'diameters_d', 0)."""
    text = ""
    for part in parts:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


SCHEMA_TYPES = {"number": "a number", "integer": "an integer", "string": "a string", "array": "a list",
                "object": "a mapping", "boolean": "true or false"}


def key_parts(path):
    """('profiles', 'ci', 'diameters_d', 0) from 'profiles.ci.diameters_d[0]' (key_path's text) or from such a tuple."""
    if isinstance(path, str):
        return tuple(int(index) if index else key for key, index in re.findall(r"([^.\[\]]+)|\[(\d+)\]", path))
    return tuple(path)


class ConfigSources:
    """Where each value of the configuration came from, for the front of a refusal: the layers Snakemake merges, in
    its order, the last on top (study/config.yaml, the configfile: of the Snakefile; each --configfile FILE in the
    order given; each --config KEY=VALUE in the order given), each as (label, mapping, whether it is a file read).
    Snakemake's merge (snakemake.utils.update_config) descends into a mapping key by key and replaces anything else
    whole (a list, a number): a value at a key path is the topmost layer's that sets it, either at the path itself or
    by a value other than a mapping above it (profiles.ci.diameters_d[0] is the element of the topmost list given for
    profiles.ci.diameters_d); a mapping at the path is the union of every layer's down to one that replaced it."""

    def __init__(self, layers):
        self.layers = list(layers)

    @classmethod
    def single_file(cls, config, label="study/config.yaml"):
        """The whole configuration from one file (what the check reads without Snakemake, and the tests)."""
        return cls([(label, config, True)])

    def labels(self, path):
        """The labels of the layers whose values make the configuration's value at the key path, bottom first: one
        for a leaf; for a mapping, each layer that gives some of it; none where no layer gives it."""
        found = []
        for label, data, _ in reversed(self.layers):
            node = data
            for part in key_parts(path):
                if not isinstance(node, dict) or part not in node:
                    break
                node = node[part]
            else:  # the layer gives the path: a leaf replaces what lies below it, a mapping is merged with it
                found.append(label)
                if isinstance(node, dict):
                    continue
                break
            if not isinstance(node, dict):  # a list or a value above the path: this layer replaced it whole
                found.append(label)
                break
        return list(reversed(found))

    def files(self):
        """The files read, in the order they are merged: what a refusal of a missing key names."""
        return ", ".join(label for label, _, is_file in self.layers if is_file) or "the configuration"

    def of(self, path):
        """Where the value at the key path came from: its layers' labels; the files read where no layer gives it."""
        return " and ".join(self.labels(path)) or self.files()

    def prefix(self, *paths):
        """The front of a refusal about the values at these key paths: "SOURCE: " where one source gave them all, else
        "SOURCE (key path, ...), SOURCE (key path): ", in the order of the paths."""
        groups = {}
        for path in paths:
            groups.setdefault(self.of(path), []).append(path if isinstance(path, str) else key_path(path))
        if len(groups) == 1:
            return f"{next(iter(groups))}: "
        return ", ".join(f"{label} ({', '.join(dict.fromkeys(keys))})" for label, keys in groups.items()) + ": "

    def missing(self):
        """The front of a refusal about a key that no layer gives: the files read."""
        return f"{self.files()}: "


def given_path(path, argv=None):
    """A --configfile's path as the command line gave it (Snakemake keeps only its absolute path): the argument of
    sys.argv that names it, else the path relative to the working directory where it lies below it, else as kept."""
    for arg in sys.argv[1:] if argv is None else argv:
        for text in (arg, arg.partition("=")[2] if arg.startswith("--configfile") else ""):
            if text and os.path.abspath(text) == path:
                return text
    relative = os.path.relpath(path)
    return path if relative.startswith("..") else relative


def workflow_sources(workflow, config):
    """The layers of a Snakemake 7 workflow's configuration (ConfigSources), read again from what the workflow keeps:
    workflow.configfiles (the --configfile paths, made absolute, then each configfile: of the Snakefile that
    exists), workflow.overwrite_configfiles (the --configfile paths) and workflow.config_args (each --config
    KEY=VALUE as given, read again with Snakemake's own parse_config). Where their merge is not the configuration
    the workflow has (another Snakemake that merges otherwise), one layer that names them all."""
    import copy
    import types

    cli_files = list(getattr(workflow, "overwrite_configfiles", None) or [])
    own_files = list(getattr(workflow, "configfiles", None) or [])[len(cli_files):]
    config_args = list(getattr(workflow, "config_args", None) or [])
    try:
        from snakemake import parse_config
        from snakemake.io import load_configfile
        from snakemake.utils import update_config
        layers = [(path, load_configfile(path), True) for path in own_files]
        layers += [(given_path(path), load_configfile(path), True) for path in cli_files]
        layers += [(f"--config {arg}", parse_config(types.SimpleNamespace(config=[arg])), False) for arg in config_args]
        merged = {}
        for _, data, _ in layers:
            update_config(merged, copy.deepcopy(data))
    except Exception:  # a Snakemake without these (another version): the one layer below
        layers, merged = [], None
    if merged != config:
        names = own_files + [given_path(path) for path in cli_files] + [f"--config {arg}" for arg in config_args]
        return ConfigSources([(f"the configuration ({', '.join(names or ['study/config.yaml'])})", config, True)])
    return ConfigSources(layers)


def schema_problem(error, sources):
    """The lines for one way the configuration breaks study/config.schema.yaml (a jsonschema ValidationError): the
    key path, the value and what the schema expects, in the schema's own numbers, then the rule's description
    where the schema gives one; one line per key where the error is about several (keys missing from a mapping,
    or not of it: they were once one line, joined by "; ", of which only the first said study/config.yaml). jsonschema's own message ("[6] is too short", "Failed validating 'minItems' in
    schema[...]") named neither the key in the file's terms nor what was expected."""
    path, rule, value = list(error.absolute_path), error.validator_value, error.instance
    where = key_path(path) or "the configuration"
    kind = error.validator
    if kind == "type":
        expected = " or ".join(SCHEMA_TYPES.get(t, t) for t in ([rule] if isinstance(rule, str) else rule))
        text = f"{where} is {shown(value)}; expected {expected}"
        if "string" in ([rule] if isinstance(rule, str) else rule) and type(value) in (int, float):
            # Snakemake tries a --config value as an int, then a float, before YAML: a commit hash of digits and
            # one e (9702963e0848) arrives as inf. Quoted, it stays the string.
            text += (f" (on the command line, --config {where}=V is read as a number where V looks like one: "
                     f"quote it, {where}=\"'V'\")")
        for _, number_text, fixed in number_like_strings(value):
            text = (f"{where}: YAML reads {number_text} as a string, not a number"
                    + (" (with an exponent, YAML 1.1 needs a dot and a signed exponent)" if "e" in number_text.lower() else "")
                    + f": write {fixed}")
        if isinstance(value, float) and value.is_integer() and "integer" in ([rule] if isinstance(rule, str) else rule):
            # A whole number written with a decimal point (2.0): jsonschema's own "integer" takes it (JSON has one
            # number type), the study does not (schema_problems' type checker): repeats: 2.0 slices the seeds (a
            # TypeError), batches: 6.0 reaches dem check as '6.0'. Printed as written, not as :g's "2".
            text = f"{where} is {value!r}, a number with a decimal point; expected {expected}: write {int(value)}"
        if isinstance(value, str) and reads_as_number(value):
            # Text that YAML reads as a number where it is not quoted: the file quoted it, or it came inside a
            # --config mapping (Snakemake reads those values with YAML's BaseLoader, all text). The advice above
            # ("write 0.5" for "0.5", "write 3.0" for an integer key's "3") was no advice.
            text = (f"{where} is {value!r}, text, not a number (quoted in the file, or given inside a --config mapping, "
                    f"whose values Snakemake passes as text); expected {expected}: write {value} unquoted in a YAML "
                    "file (--configfile)")
    elif kind == "required":
        missing = [k for k in rule if k not in value]
        return [f"{sources.missing()}{key_path(path + [k])} is missing; expected it (a required key)" for k in missing]
    elif kind == "additionalProperties":
        known = sorted(error.schema.get("properties", {}))
        extra = [k for k in value if k not in known]
        # The nearest known key for a likely misspelling, as dem's scene reader gives (profiles.ci.fill_heigth_d
        # listed the twelve keys and left the reader to find fill_height_d among them).
        def nearest(k):
            close = difflib.get_close_matches(str(k), known, n=1, cutoff=0.8)
            return f" (did you mean '{close[0]}'?)" if close else ""
        return [f"{sources.prefix(path + [k])}{key_path(path + [k])} is not a key of the configuration; expected one of "
                f"{', '.join(known)}{nearest(k)}" for k in extra]
    elif kind in ("minItems", "maxItems"):
        text = (f"{where} is {shown(value)}, {len(value)} entr{'y' if len(value) == 1 else 'ies'}; expected at "
                f"{'least' if kind == 'minItems' else 'most'} {rule}")
    elif kind in ("minProperties", "maxProperties"):
        text = (f"{where} has {len(value)} entr{'y' if len(value) == 1 else 'ies'}; expected at "
                f"{'least' if kind == 'minProperties' else 'most'} {rule}")
    elif kind == "uniqueItems":
        repeated = sorted({shown(v) for i, v in enumerate(value) if v in value[:i]})
        text = f"{where} is {shown(value)}, which lists {', '.join(repeated)} more than once; expected each once"
    elif kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        bound = {"minimum": "at least", "maximum": "at most", "exclusiveMinimum": "above",
                 "exclusiveMaximum": "below"}[kind]
        text = f"{where} is {shown(value)}; expected a value {bound} {shown(rule)}"
    elif kind == "enum":
        text = f"{where} is {shown(value)}; expected one of {', '.join(shown(v) for v in rule)}"
    else:  # a keyword the schema does not use today: jsonschema's own words, with the key path
        text = f"{where}: {error.message}"
    description = error.schema.get("description") if isinstance(error.schema, dict) else None
    if description:
        text += f" ({description})"
    return [f"{sources.prefix(path) if path else sources.missing()}{text}"]


def schema_problems(config, schema_path, sources=None):
    """Every problem of the configuration against the schema (the source of its rules), one line each, in the
    order of their key paths, each beginning with where its value came from (sources, a ConfigSources: by default
    the whole configuration is study/config.yaml's)."""
    sources = sources or ConfigSources.single_file(config)
    import jsonschema
    with open(schema_path) as f:
        schema = yaml.safe_load(f)
    # The schema's "integer" is Python's int here: jsonschema takes a float with no fractional part (2.0) for one,
    # which the study's code uses as a count or an index (a slice of the seeds, a --set feeding.batches=) and the
    # engine refuses, or Python with a TypeError.
    base = jsonschema.validators.validator_for(schema)
    checker = base.TYPE_CHECKER.redefine(
        "integer", lambda _, value: isinstance(value, int) and not isinstance(value, bool))
    errors = jsonschema.validators.extend(base, type_checker=checker)(schema).iter_errors(config)
    # jsonschema gives one "required" error per missing key, each with the whole list of the mapping's required
    # keys: each error names every missing key of its mapping (there is no other way to tell which key it is
    # about), and the repeats are dropped here (two keys missing were once two lines, each naming both).
    return list(dict.fromkeys(line for e in sorted(errors, key=lambda e: (key_path(e.absolute_path), e.validator))
                              for line in schema_problem(e, sources)))
