"""Scenarios from a YAML file, YAML text or a dict (lib/scenario)."""
import os

import yaml

from . import _steplab


class Scenario:
    """A loaded, validated scenario.

    ``path`` is the file it came from (None for a dict or text), ``text``
    its YAML text; the C++ object is ``native``. Read-only views of the
    main fields: ``file``, ``description``, ``default_controller``,
    ``plant``, ``control_period_s``, ``duration_s``, ``ticks``, ``steps``.
    """

    def __init__(self, native, text, path=None):
        self.native = native
        self.text = text
        self.path = path

    def __getattr__(self, name):
        return getattr(self.native, name)

    def __repr__(self):
        return "<steplab.Scenario %s>" % self.native.file


def load_scenario(source, name=None):
    """A Scenario from a path, YAML text (a str with a newline) or a dict.

    A dict is written as YAML text (PyYAML) and parsed by the C++ loader,
    so the checks and messages are the file's. ``name`` names a dict or a
    text in error messages and in the run's summary (default: "scenario").
    Bad content raises steplab.InputError with the C++ message.
    """
    if isinstance(source, Scenario):
        return source
    if isinstance(source, dict):
        text = yaml.safe_dump(source, sort_keys=False)
        return Scenario(_steplab._parse_scenario(text, name or "scenario"), text)
    if isinstance(source, str) and "\n" in source:
        return Scenario(_steplab._parse_scenario(source, name or "scenario"), source)
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        native = _steplab._load_scenario(path)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        return Scenario(native, text, os.path.abspath(path))
    raise TypeError("load_scenario: expected a path, YAML text, a dict or a Scenario, got %s"
                    % type(source).__name__)


def nominal_plan(scenario):
    """The nominal footstep plan `steplab simulate` starts from, as arrays."""
    return _steplab._nominal_plan(load_scenario(scenario).native)
