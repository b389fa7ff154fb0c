"""Bad model files raise ``whirlmb.errors.ModelError`` naming file, key path and reason.

Reference: the contract in ``docs/contract/model-format.md`` ("A bad file gets one clear
error naming the file, the key and what is wrong") and the key-path convention of
``whirlmb/errors.py`` (dotted paths, arrays of tables counted from 1).

Every case starts from ``BASE``, a small valid model that uses every table of the format,
and changes one thing in it.
"""

import math
import textwrap

import pytest

from whirlmb.analysis import run_modes
from whirlmb.errors import ModelError
from whirlmb.model import load_model

BASE = textwrap.dedent("""\
    [model]
    name = "base"
    description = "small valid model touching every table"

    [materials.steel]
    E = 210.0e9
    rho = 7800.0
    nu = 0.3

    [materials.alu]
    E = 70.0e9
    rho = 2700.0
    G = 27.0e9

    [sections.bar]
    material = "steel"
    shape = "rectangle"
    b = 0.02
    h = 0.01

    [sections.rod]
    material = "alu"
    shape = "circle"
    d = 0.026

    [nodes]
    root = [0.0, 0.0, 0.0]
    mid = [0.0, 1.0, 0.0]
    tip = [0.0, 2.0, 0.0]
    pod = [0.0, 2.0, 0.5]
    hub = [-0.5, 2.0, 0.5]

    [[beams]]
    name = "wing"
    from = "root"
    to = "mid"
    section = "bar"
    elements = 4
    up = [1.0, 0.0, 0.0]

    [[beams]]
    name = "outboard"
    from = "mid"
    to = "tip"
    section = "bar"
    elements = 3
    up = [1.0, 0.0, 0.0]

    [[rigid]]
    from = "tip"
    to = "pod"

    [[rigid]]
    from = "pod"
    to = "hub"

    [[masses]]
    node = "pod"
    m = 5.0
    inertia = [0.1, 0.1, 0.1]

    [[springs]]
    node = "mid"
    k = [0.0, 0.0, 1000.0, 0.0, 0.0, 0.0]
    c = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]

    [[supports]]
    node = "root"
    fix = "all"

    [damping]
    ratio = 0.01
    modes = 2

    [[rotors]]
    name = "prop"
    hub = "hub"
    axis = [-1.0, 0.0, 0.0]
    blades = 4
    coupling = "full"
    speed = 100.0

    [rotors.nodes]
    hinge = [0.0, 0.0, 0.05]
    blade_tip = [0.0, 0.0, 0.5]
    weight = [0.0, 0.0, 0.55]

    [[rotors.beams]]
    name = "blade"
    from = "hinge"
    to = "blade_tip"
    section = "rod"
    elements = 2
    up = [0.0, 1.0, 0.0]

    [[rotors.rigid]]
    from = "blade_tip"
    to = "weight"

    [[rotors.masses]]
    node = "weight"
    m = [0.1, 0.1, 0.1]

    [[rotors.roots]]
    node = "hinge"
    hinge = ["ry"]
    k = [100.0]
    c = [[1.0], [1.0], [1.0], [0.0]]

    [aero]
    density = 1.225
    flow = [1.0, 0.0, 0.0]

    [[aero.strips]]
    beam = "wing"
    chord = 0.5
    elastic_axis = 0.4

    [[aero.propellers]]
    rotor = "prop"
    radius = 0.5
    chord = 0.05
    pitch_075 = 0.5
""")


def mutate(old, new, text: str = BASE) -> str:
    """``text`` with the one occurrence of ``old`` replaced by ``new`` (tuples: several, in turn)."""
    if isinstance(old, tuple):
        for o, n in zip(old, new, strict=True):
            text = mutate(o, n, text)
        return text
    assert text.count(old) == 1, f"test set-up: {old!r} occurs {text.count(old)} times in BASE"
    return text.replace(old, new)


def write(tmp_path, text: str, name: str = "model.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def load_error(path) -> ModelError:
    with pytest.raises(ModelError) as info:
        load_model(path)
    return info.value


def check_error(err: ModelError, path, key: str, mentions=()):
    """``key`` ending in ``*`` is a prefix (nested list items); ``mentions`` must be in the reason."""
    assert err.file == str(path)
    if key.endswith("*"):
        assert err.key.startswith(key[:-1]), f"key {err.key!r} should start with {key[:-1]!r}"
    else:
        assert err.key == key, f"key {err.key!r}, expected {key!r} (reason: {err.reason})"
    for word in mentions:
        assert word in err.reason, f"reason {err.reason!r} should mention {word!r}"
    # the one-line form of errors.py: FILE: KEY: REASON (FILE: REASON without a key)
    expected = f"{err.file}: {err.key}: {err.reason}" if err.key else f"{err.file}: {err.reason}"
    assert str(err) == expected
    assert "\n" not in str(err)


# --- the base model is valid -----------------------------------------------------------
def test_base_model_loads(tmp_path):
    """BASE must load; the values read back are those written in BASE."""
    model = load_model(write(tmp_path, BASE))
    assert model.name == "base"
    assert set(model.materials) == {"steel", "alu"}
    assert model.materials["steel"].G == pytest.approx(210.0e9 / (2.0 * 1.3))
    assert model.sections["bar"].A == pytest.approx(0.02 * 0.01)
    assert model.sections["rod"].A == pytest.approx(math.pi * 0.026**2 / 4.0)
    assert [b.name for b in model.beams] == ["wing", "outboard"]
    assert len(model.rigid) == 2 and len(model.masses) == 1 and len(model.springs) == 1
    assert model.supports[0].dofs == ("x", "y", "z", "rx", "ry", "rz")
    assert model.damping.ratio == 0.01 and model.damping.modes == 2
    rotor = model.rotor("prop")
    assert rotor.blades == 4 and rotor.axis == (-1.0, 0.0, 0.0)
    assert rotor.roots[0].hinge == ("ry",)
    assert rotor.roots[0].k == ((100.0,),) * 4
    assert rotor.roots[0].c == ((1.0,), (1.0,), (1.0,), (0.0,))
    assert model.aero.strips[0].beam == "wing"
    assert model.aero.propellers[0].rotor == "prop"


def test_huge_direction_components_are_normalised(tmp_path):
    """A finite axis like [1e200, 0, 0] is the unit x axis (regression: its norm overflowed
    to inf and the axis came back as the zero vector)."""
    model = load_model(
        write(tmp_path, mutate("axis = [-1.0, 0.0, 0.0]", "axis = [-1e200, 0.0, 0.0]"))
    )
    assert model.rotors[0].axis == (-1.0, 0.0, 0.0)


# --- one mutation of BASE per case --------------------------------------------------------
# (id, old text, new text, expected key (``*`` = prefix), words the reason must contain)
CASES = [
    # undefined names
    (
        "undefined-node-in-beam",
        'from = "root"\nto = "mid"',
        'from = "rooot"\nto = "mid"',
        "beams[1].from",
        ["undefined node", "rooot", "did you mean 'root'"],
    ),
    (
        "undefined-section-in-beam",
        'to = "tip"\nsection = "bar"',
        'to = "tip"\nsection = "baar"',
        "beams[2].section",
        ["undefined section", "baar", "did you mean 'bar'"],
    ),
    (
        "undefined-material-in-section",
        'material = "alu"',
        'material = "aluminium"',
        "sections.rod.material",
        ["undefined material", "aluminium"],
    ),
    (
        "undefined-beam-in-strip",
        'beam = "wing"',
        'beam = "wnig"',
        "aero.strips[1].beam",
        ["wnig", "did you mean 'wing'"],
    ),
    (
        "undefined-rotor-in-propeller",
        'rotor = "prop"',
        'rotor = "main"',
        "aero.propellers[1].rotor",
        ["undefined rotor", "main"],
    ),
    (
        "undefined-hub-node",
        'hub = "hub"',
        'hub = "hubb"',
        "rotors[1].hub",
        ["hubb", "did you mean 'hub'"],
    ),
    ("hub-is-a-rotor-node", 'hub = "hub"', 'hub = "hinge"', "rotors[1].hub", ["hinge"]),
    (
        "undefined-root-node",
        '[[rotors.roots]]\nnode = "hinge"',
        '[[rotors.roots]]\nnode = "hing"',
        "rotors[1].roots[1].node",
        ["hing", "did you mean 'hinge'"],
    ),
    (
        "undefined-node-in-rotor-beam",
        'to = "blade_tip"\nsection',
        'to = "tip"\nsection',
        "rotors[1].beams[1].to",
        ["'tip'"],
    ),
    ("undefined-node-in-mass", 'node = "pod"', 'node = "nacelle"', "masses[1].node", ["nacelle"]),
    (
        "undefined-node-in-rotor-mass",
        'node = "weight"',
        'node = "wieght"',
        "rotors[1].masses[1].node",
        ["wieght", "did you mean 'weight'"],
    ),
    (
        "undefined-node-in-spring",
        'node = "mid"\nk',
        'node = "middle"\nk',
        "springs[1].node",
        ["middle"],
    ),
    (
        "undefined-node-in-spring-pair",
        'node = "mid"\nk',
        'nodes = ["mid", "nowhere"]\nk',
        "springs[1].nodes[2]",
        ["nowhere"],
    ),
    (
        "undefined-node-in-support",
        'node = "root"\nfix',
        'node = "base"\nfix',
        "supports[1].node",
        ["base"],
    ),
    (
        "undefined-node-in-rigid",
        'from = "tip"\nto = "pod"',
        'from = "tpi"\nto = "pod"',
        "rigid[1].from",
        ["tpi", "did you mean 'tip'"],
    ),
    (
        "undefined-node-in-rotor-rigid",
        'from = "blade_tip"\nto = "weight"',
        'from = "blade_tip"\nto = "w"',
        "rotors[1].rigid[1].to",
        ["'w'"],
    ),
    # wrong types
    ("string-for-number", "E = 210.0e9", 'E = "210e9"', "materials.steel.E", ["number", "210e9"]),
    (
        "boolean-for-number",
        "rho = 2700.0",
        "rho = true",
        "materials.alu.rho",
        ["number", "boolean"],
    ),
    (
        "boolean-for-integer",
        "elements = 4",
        "elements = true",
        "beams[1].elements",
        ["whole number", "boolean"],
    ),
    (
        "float-for-integer",
        "blades = 4",
        "blades = 4.0",
        "rotors[1].blades",
        ["whole number", "4.0"],
    ),
    (
        "number-for-string",
        'to = "tip"\nsection = "bar"',
        'to = "tip"\nsection = 5',
        "beams[2].section",
        ["string"],
    ),
    ("boolean-for-name", 'name = "base"', "name = false", "model.name", ["string", "boolean"]),
    (
        "node-list-too-short",
        "root = [0.0, 0.0, 0.0]",
        "root = [0.0, 0.0]",
        "nodes.root",
        ["3", "list of 2"],
    ),
    (
        "spring-k-five-values",
        "k = [0.0, 0.0, 1000.0, 0.0, 0.0, 0.0]",
        "k = [0.0, 0.0, 1000.0, 0.0, 0.0]",
        "springs[1].k",
        ["6", "list of 5"],
    ),
    (
        "inertia-four-values",
        "inertia = [0.1, 0.1, 0.1]",
        "inertia = [0.1, 0.1, 0.1, 0.1]",
        "masses[1].inertia",
        ["3"],
    ),
    (
        "string-in-node-list",
        "mid = [0.0, 1.0, 0.0]",
        'mid = [0.0, "1.0", 0.0]',
        "nodes.mid[2]",
        ["number"],
    ),
    (
        "number-for-vector",
        "axis = [-1.0, 0.0, 0.0]",
        "axis = -1.0",
        "rotors[1].axis",
        ["list of 3"],
    ),
    ("table-for-number", "d = 0.026", "d = {value = 0.026}", "sections.rod.d", ["table"]),
    (
        "table-for-node",
        "tip = [0.0, 2.0, 0.0]",
        "tip = {x = 0.0, y = 2.0, z = 0.0}",
        "nodes.tip",
        ["table"],
    ),
    (
        "value-for-table",
        ("[damping]\nratio = 0.01\nmodes = 2\n", "[model]\n"),
        ("", "damping = 0.01\n[model]\n"),
        "damping",
        ["expected a table"],
    ),
    (
        "table-for-array-of-tables",
        '[[springs]]\nnode = "mid"\n',
        '[springs]\nnode = "mid"\n',
        "springs",
        ["array of tables", "got a table"],
    ),
    (
        "value-for-model-table",
        '[model]\nname = "base"\ndescription = "small valid model touching every table"\n',
        'model = "base"\n',
        "model",
        ["expected a table"],
    ),
    ("bad-shape", 'shape = "circle"', 'shape = "square"', "sections.rod.shape", ["square"]),
    (
        "bad-coupling",
        'coupling = "full"',
        'coupling = "half"',
        "rotors[1].coupling",
        ["half", "partial"],
    ),
    (
        "bad-lift-slope-name",
        "elastic_axis = 0.4",
        'elastic_axis = 0.4\nlift_slope = "round"',
        "aero.strips[1].lift_slope",
        ["round", "elliptic"],
    ),
    # non-finite values
    ("nan-modulus", "E = 210.0e9", "E = nan", "materials.steel.E", ["finite", "nan"]),
    ("inf-density", "rho = 7800.0", "rho = inf", "materials.steel.rho", ["finite", "inf"]),
    (
        "nan-coordinate",
        "root = [0.0, 0.0, 0.0]",
        "root = [nan, 0.0, 0.0]",
        "nodes.root[1]",
        ["finite"],
    ),
    ("inf-chord", "chord = 0.5\n", "chord = inf\n", "aero.strips[1].chord", ["finite"]),
    ("minus-inf-speed", "speed = 100.0", "speed = -inf", "rotors[1].speed", ["finite"]),
    (
        "nan-spring-k",
        "k = [0.0, 0.0, 1000.0, 0.0, 0.0, 0.0]",
        "k = [0.0, 0.0, nan, 0.0, 0.0, 0.0]",
        "springs[1].k[3]",
        ["finite"],
    ),
    (
        "nan-per-blade-c",
        "c = [[1.0], [1.0], [1.0], [0.0]]",
        "c = [[1.0], [nan], [1.0], [0.0]]",
        "rotors[1].roots[1].c[2]*",
        ["finite"],
    ),
    # non-positive physical values
    ("zero-modulus", "E = 210.0e9", "E = 0.0", "materials.steel.E", ["positive", "0"]),
    ("negative-modulus", "E = 70.0e9", "E = -70.0e9", "materials.alu.E", ["positive", "-7e+10"]),
    (
        "negative-density",
        "rho = 7800.0",
        "rho = -7800.0",
        "materials.steel.rho",
        ["negative", "-7800"],
    ),
    ("negative-shear-modulus", "G = 27.0e9", "G = -27.0e9", "materials.alu.G", ["positive"]),
    ("poisson-ratio-half", "nu = 0.3", "nu = 0.5", "materials.steel.nu", ["0.5"]),
    ("negative-mass", "m = 5.0", "m = -5.0", "masses[1].m", ["negative", "-5"]),
    (
        "negative-mass-component",
        "m = [0.1, 0.1, 0.1]",
        "m = [0.1, -0.1, 0.1]",
        "rotors[1].masses[1].m[2]",
        ["negative", "-0.1"],
    ),
    (
        "zero-mass-and-inertia",
        "m = 5.0\ninertia = [0.1, 0.1, 0.1]",
        "m = 0.0",
        "masses[1].m",
        ["zero"],
    ),
    ("zero-diameter", "d = 0.026", "d = 0", "sections.rod.d", ["positive", "0"]),
    ("negative-width", "b = 0.02", "b = -0.02", "sections.bar.b", ["positive"]),
    (
        "tube-wall-too-thick",
        'shape = "circle"\nd = 0.026',
        'shape = "tube"\nd = 0.026\nt = 0.02',
        "sections.rod.t",
        ["0.02", "radius"],
    ),
    ("zero-elements", "elements = 4", "elements = 0", "beams[1].elements", ["at least 1", "0"]),
    ("zero-blades", "blades = 4", "blades = 0", "rotors[1].blades", ["at least 1"]),
    (
        "negative-spring-k",
        "k = [0.0, 0.0, 1000.0, 0.0, 0.0, 0.0]",
        "k = [0.0, 0.0, -1000.0, 0.0, 0.0, 0.0]",
        "springs[1].k[3]",
        ["negative"],
    ),
    (
        "zero-spring",
        "k = [0.0, 0.0, 1000.0, 0.0, 0.0, 0.0]\nc = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]",
        "k = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        "springs[1].k",
        ["zero"],
    ),
    (
        "negative-hinge-stiffness",
        "k = [100.0]",
        "k = [-100.0]",
        "rotors[1].roots[1].k[1]",
        ["negative"],
    ),
    ("negative-speed", "speed = 100.0", "speed = -100.0", "rotors[1].speed", ["negative"]),
    ("zero-air-density", "density = 1.225", "density = 0.0", "aero.density", ["positive"]),
    (
        "elastic-axis-outside-chord",
        "elastic_axis = 0.4",
        "elastic_axis = 1.5",
        "aero.strips[1].elastic_axis",
        ["1.5"],
    ),
    (
        "negative-propeller-radius",
        "radius = 0.5",
        "radius = -0.5",
        "aero.propellers[1].radius",
        ["positive"],
    ),
    # zero-length beams
    (
        "zero-length-beam",
        "mid = [0.0, 1.0, 0.0]",
        "mid = [0.0, 0.0, 0.0]",
        "beams[1].to",
        ["zero-length", "root", "mid"],
    ),
    (
        "zero-length-rotor-beam",
        "blade_tip = [0.0, 0.0, 0.5]",
        "blade_tip = [0.0, 0.0, 0.05]",
        "rotors[1].beams[1].to",
        ["zero-length"],
    ),
    (
        "beam-to-itself",
        'from = "mid"\nto = "tip"',
        'from = "mid"\nto = "mid"',
        "beams[2].to",
        ["zero-length"],
    ),
    # unknown tables and keys
    (
        "typo-key-rhoo",
        "rho = 7800.0",
        "rhoo = 7800.0",
        "materials.steel.rhoo",
        ["unknown key 'rhoo'", "did you mean 'rho'"],
    ),
    (
        "typo-table-sectoins",
        "[sections.rod]",
        "[sectoins.rod]",
        "sectoins",
        ["unknown key 'sectoins'", "did you mean 'sections'"],
    ),
    ("typo-array-support", "[[supports]]", "[[support]]", "support", ["did you mean 'supports'"]),
    ("typo-key-in-rotor", "blades = 4", "blade = 4", "rotors[1].blade", ["did you mean 'blades'"]),
    (
        "typo-speed-in-rotor",
        "speed = 100.0",
        "spead = 100.0",
        "rotors[1].spead",
        ["did you mean 'speed'"],
    ),
    (
        "typo-rotor-nodes-table",
        "[rotors.nodes]",
        "[rotors.node]",
        "rotors[1].node",
        ["did you mean 'nodes'"],
    ),
    (
        "unknown-key-in-rotor",
        "speed = 100.0",
        'speed = 100.0\ncolour = "red"',
        "rotors[1].colour",
        ["unknown key 'colour'", "allowed:"],
    ),
    (
        "typo-key-in-root",
        "k = [100.0]",
        "kk = [100.0]",
        "rotors[1].roots[1].kk",
        ["did you mean 'k'"],
    ),
    (
        "typo-key-in-beam",
        "elements = 3",
        "element = 3",
        "beams[2].element",
        ["did you mean 'elements'"],
    ),
    (
        "typo-strips-table",
        "[[aero.strips]]",
        "[[aero.strip]]",
        "aero.strip",
        ["did you mean 'strips'"],
    ),
    (
        "typo-in-model-table",
        'description = "',
        'descripton = "',
        "model.descripton",
        ["did you mean 'description'"],
    ),
    (
        "key-of-other-shape",
        "d = 0.026",
        "d = 0.026\nb = 0.02",
        "sections.rod.b",
        ["unknown key 'b'"],
    ),
    # DOF names
    ("bad-dof-in-fix", 'fix = "all"', 'fix = ["x", "rw"]', "supports[1].fix[2]", ["'rw'", "rz"]),
    ("bad-fix-word", 'fix = "all"', 'fix = "everything"', "supports[1].fix", ["everything"]),
    ("repeated-dof-in-fix", 'fix = "all"', 'fix = ["x", "x"]', "supports[1].fix", ["repeated"]),
    (
        "bad-dof-in-hinge",
        'hinge = ["ry"]',
        'hinge = ["rw"]',
        "rotors[1].roots[1].hinge[1]",
        ["'rw'"],
    ),
    (
        "translation-in-hinge",
        'hinge = ["ry"]',
        'hinge = ["x"]',
        "rotors[1].roots[1].hinge[1]",
        ["'x'", "rx, ry, rz"],
    ),
    (
        "empty-hinge",
        'hinge = ["ry"]',
        "hinge = []",
        "rotors[1].roots[1].hinge",
        ["released rotations"],
    ),
    # zero directions, parallel up
    (
        "zero-axis",
        "axis = [-1.0, 0.0, 0.0]",
        "axis = [0.0, 0.0, 0.0]",
        "rotors[1].axis",
        ["zero vector"],
    ),
    ("zero-flow", "flow = [1.0, 0.0, 0.0]", "flow = [0.0, 0.0, 0.0]", "aero.flow", ["zero vector"]),
    (
        "zero-up",
        "elements = 4\nup = [1.0, 0.0, 0.0]",
        "elements = 4\nup = [0.0, 0.0, 0.0]",
        "beams[1].up",
        ["zero vector"],
    ),
    (
        "up-parallel-to-beam",
        "elements = 4\nup = [1.0, 0.0, 0.0]",
        "elements = 4\nup = [0.0, -2.0, 0.0]",
        "beams[1].up",
        ["parallel"],
    ),
    (
        "up-parallel-to-rotor-beam",
        "up = [0.0, 1.0, 0.0]",
        "up = [0.0, 0.0, 1.0]",
        "rotors[1].beams[1].up",
        ["parallel"],
    ),
    # per-blade root data
    (
        "per-blade-c-three-for-four",
        "c = [[1.0], [1.0], [1.0], [0.0]]",
        "c = [[1.0], [1.0], [1.0]]",
        "rotors[1].roots[1].c",
        ["3 entries for 4 blades"],
    ),
    (
        "per-blade-c-five-for-four",
        "c = [[1.0], [1.0], [1.0], [0.0]]",
        "c = [[1.0], [1.0], [1.0], [0.0], [0.0]]",
        "rotors[1].roots[1].c",
        ["5 entries for 4 blades"],
    ),
    (
        "per-blade-entry-two-values",
        "c = [[1.0], [1.0], [1.0], [0.0]]",
        "c = [[1.0], [1.0, 2.0], [1.0], [0.0]]",
        "rotors[1].roots[1].c[2]*",
        ["list of 1", "list of 2"],
    ),
    (
        "per-blade-entry-empty",
        "c = [[1.0], [1.0], [1.0], [0.0]]",
        "c = [[1.0], [1.0], [], [0.0]]",
        "rotors[1].roots[1].c*",
        ["list of 1"],
    ),
    (
        "hinge-k-two-values-for-one-dof",
        "k = [100.0]",
        "k = [100.0, 100.0]",
        "rotors[1].roots[1].k",
        ["list of 1", "list of 2"],
    ),
    ("hinge-k-without-hinge", 'hinge = ["ry"]\n', "", "rotors[1].roots[1].k", ["hinge"]),
    # materials: exactly one of nu and G
    ("both-nu-and-G", "nu = 0.3", "nu = 0.3\nG = 80.0e9", "materials.steel", ["'nu'", "'G'"]),
    ("neither-nu-nor-G", "G = 27.0e9\n", "", "materials.alu", ["'nu'", "'G'"]),
    # rigid links
    (
        "rigid-link-to-itself",
        'from = "tip"\nto = "pod"',
        'from = "tip"\nto = "tip"',
        "rigid[1].to",
        ["'tip'", "two different nodes"],
    ),
    ("rigid-loop", 'from = "pod"\nto = "hub"', 'from = "pod"\nto = "tip"', "rigid[*", ["loop"]),
    (
        "rigid-three-node-loop",
        'from = "pod"\nto = "hub"',
        'from = "pod"\nto = "hub"\n\n[[rigid]]\nfrom = "hub"\nto = "tip"',
        "rigid[*",
        ["loop"],
    ),
    (
        "node-follows-two-links",
        'from = "pod"\nto = "hub"',
        'from = "tip"\nto = "pod"',
        "rigid[2].to",
        ["'pod'", "already follows"],
    ),
    (
        "rotor-rigid-link-to-itself",
        'from = "blade_tip"\nto = "weight"',
        'from = "weight"\nto = "weight"',
        "rotors[1].rigid[1].to",
        ["'weight'"],
    ),
    # springs
    (
        "spring-with-node-and-nodes",
        'node = "mid"\nk',
        'node = "mid"\nnodes = ["mid", "tip"]\nk',
        "springs[1]",
        ["'node'", "'nodes'"],
    ),
    ("spring-without-node", 'node = "mid"\nk', "k", "springs[1]", ["'node'", "'nodes'"]),
    (
        "spring-between-same-node",
        'node = "mid"\nk',
        'nodes = ["mid", "mid"]\nk',
        "springs[1].nodes",
        ["'mid'", "twice"],
    ),
    (
        "spring-nodes-three",
        'node = "mid"\nk',
        'nodes = ["root", "mid", "tip"]\nk',
        "springs[1].nodes",
        ["two node names"],
    ),
    # missing required keys and tables
    (
        "beam-without-section",
        'to = "mid"\nsection = "bar"\n',
        'to = "mid"\n',
        "beams[1].section",
        ["missing required key"],
    ),
    ("model-without-name", 'name = "base"\n', "", "model.name", ["missing required key"]),
    (
        "no-model-table",
        '[model]\nname = "base"\ndescription = "small valid model touching every table"\n',
        "",
        "model",
        ["missing"],
    ),
    ("material-without-E", "E = 70.0e9\n", "", "materials.alu.E", ["missing required key"]),
    ("section-without-d", "d = 0.026\n", "", "sections.rod.d", ["missing required key"]),
    ("rotor-without-hub", 'hub = "hub"\n', "", "rotors[1].hub", ["missing required key"]),
    (
        "rotor-without-roots",
        '[[rotors.roots]]\nnode = "hinge"\nhinge = ["ry"]\nk = [100.0]\n'
        "c = [[1.0], [1.0], [1.0], [0.0]]\n",
        "",
        "rotors[1].roots",
        ["missing required key"],
    ),
    ("strip-without-chord", "chord = 0.5\n", "", "aero.strips[1].chord", ["missing required key"]),
    (
        "propeller-geometry-incomplete",
        "pitch_075 = 0.5\n",
        "",
        "aero.propellers[1].pitch_075",
        ["radius, chord and pitch_075"],
    ),
    ("aero-without-density", "density = 1.225\n", "", "aero.density", ["missing required key"]),
    # damping
    ("damping-ratio-one", "ratio = 0.01", "ratio = 1.0", "damping.ratio", ["below 1", "1"]),
    ("damping-ratio-above-one", "ratio = 0.01", "ratio = 2.5", "damping.ratio", ["below 1", "2.5"]),
    ("damping-ratio-negative", "ratio = 0.01", "ratio = -0.01", "damping.ratio", ["negative"]),
    ("damping-zero-modes", "modes = 2", "modes = 0", "damping.modes", ["at least 1"]),
    # duplicate names
    (
        "duplicate-beam-name",
        'name = "outboard"',
        'name = "wing"',
        "beams[2].name",
        ["duplicate", "wing"],
    ),
]


@pytest.mark.parametrize(
    "old, new, key, mentions", [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_bad_model_raises_model_error(tmp_path, old, new, key, mentions):
    """One change to BASE: ModelError with the expected key path and a reason naming the culprit."""
    path = write(tmp_path, mutate(old, new))
    check_error(load_error(path), path, key, mentions)


# --- the file itself ---------------------------------------------------------------------
SYNTAX_CASES = [
    ("trailing-unit", "E = 70.0e9", "E = 70.0e9 Pa"),
    ("unterminated-string", 'material = "alu"', 'material = "alu'),
    ("missing-equals", "d = 0.026", "d 0.026"),
    ("duplicate-key", "nu = 0.3", "nu = 0.3\nnu = 0.25"),
    ("duplicate-table", "[materials.alu]", "[materials.steel]"),
]


@pytest.mark.parametrize(
    "old, new", [c[1:] for c in SYNTAX_CASES], ids=[c[0] for c in SYNTAX_CASES]
)
def test_toml_syntax_error_names_the_line(tmp_path, old, new):
    """A TOML syntax error: key "" (the whole file) and the reason gives the line of the error
    (the line number is computed from the text written, as tomllib reports it)."""
    text = mutate(old, new)
    line = BASE[: BASE.index(old)].count("\n") + new.count("\n") + 1  # last line of ``new``
    path = write(tmp_path, text)
    err = load_error(path)
    check_error(err, path, "", ["TOML syntax error", f"line {line}"])


def test_syntax_error_line_number_example(tmp_path):
    """The issue's example: a bad value on line 7 is reported as "line 7"."""
    text = BASE.splitlines()
    assert text[6] == "rho = 7800.0"
    text[6] = "rho = 7800 kg/m3"
    path = write(tmp_path, "\n".join(text) + "\n")
    check_error(load_error(path), path, "", ["line 7"])


def test_missing_file(tmp_path):
    """A file that does not exist: ModelError naming the path, reason "no such file"."""
    path = tmp_path / "nope.toml"
    check_error(load_error(path), path, "", ["no such file"])


def test_directory_instead_of_file(tmp_path):
    """A directory given as the model: ModelError, reason says it is a directory."""
    check_error(load_error(tmp_path), tmp_path, "", ["directory"])


def test_non_utf8_file(tmp_path):
    """TOML must be UTF-8; a Latin-1 file is a ModelError, not a UnicodeDecodeError
    (regression: tomllib's UnicodeDecodeError escaped load_model)."""
    path = tmp_path / "latin1.toml"
    path.write_bytes(mutate('name = "base"', 'name = "caf\u00e9"').encode("latin-1"))
    check_error(load_error(path), path, "", ["TOML", "utf-8"])


def test_empty_file(tmp_path):
    """An empty file has no [model] table."""
    path = write(tmp_path, "")
    check_error(load_error(path), path, "model", ["missing"])


# --- structural errors found at analysis time ---------------------------------------------------
UNRESTRAINED = textwrap.dedent("""\
    [model]
    name = "free-z"

    [nodes]
    a = [0.0, 0.0, 0.0]

    [[masses]]
    node = "a"
    m = [1.0, 1.0, 0.0]

    [[springs]]
    node = "a"
    k = [100.0, 100.0, 0.0, 0.0, 0.0, 0.0]

    [[supports]]
    node = "a"
    fix = ["rx", "ry", "rz"]
""")


def test_direction_without_mass_or_stiffness_is_not_restrained(tmp_path):
    """Node a has neither mass nor stiffness along z: run_modes raises ModelError naming node a,
    reason "not restrained" (docs/contract/model-format.md: "a structure that is not
    restrained")."""
    path = write(tmp_path, UNRESTRAINED)
    model = load_model(path)
    with pytest.raises(ModelError) as info:
        run_modes(model)
    err = info.value
    assert err.file == str(path)
    assert err.key == "nodes.a"
    assert "not restrained" in err.reason and "'z'" in err.reason


def test_restrained_variant_runs(tmp_path):
    """Control for the test above: fixing z as well makes the same node analysable
    (two modes, sqrt(k/m)/2π = sqrt(100/1)/2π Hz each, closed form of a spring–mass)."""
    path = write(
        tmp_path, UNRESTRAINED.replace('fix = ["rx", "ry", "rz"]', 'fix = ["z", "rx", "ry", "rz"]')
    )
    result = run_modes(load_model(path))
    assert result.frequency_hz == pytest.approx([10.0 / (2.0 * math.pi)] * 2, rel=1e-9)
