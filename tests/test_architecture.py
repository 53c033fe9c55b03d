"""The package's layers: no module imports a module of a higher layer, so
there are no import cycles and the truth never depends on the controllers."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "quad_drake"

# Lowest first; a module may import its own layer and the ones before it.
LAYERS = (
    ("conventions", "files", "framework", "leg_chain", "numerics", "statics", "terrain",
     "trunk_attitude", "wiring"),
    ("robot",),
    ("plant",),
    ("estimation",),
    ("control",),
    ("forces",),
    ("motion",),
    ("analysis", "controllers", "signals", "visualization"),
    ("scenario",),
    ("station",),
    ("simulation",),
    ("comparison", "tuning", "bench"),
    ("sweep",),
    ("cli",),
)
LAYER_OF = {name: i for i, names in enumerate(LAYERS) for name in names}


def top_level(module: str) -> str:
    """The part of quad_drake a dotted module name belongs to."""
    return module.split(".")[1]


def imports(path: Path):
    """The quad_drake modules ``path`` imports (at any depth of its code)."""
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        elif isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        else:
            continue
        yield from (n for n in names if n.startswith("quad_drake.")
                    and top_level(n) not in ("models", "diagrams"))


def test_every_module_is_in_a_layer_and_imports_only_lower_layers():
    sources = [p for p in PACKAGE.rglob("*.py") if p.name != "__init__.py"
               or p.parent != PACKAGE]
    assert len(sources) > 20
    for path in sources:
        own = path.relative_to(PACKAGE).parts[0].removesuffix(".py")
        assert own in LAYER_OF, f"{path}: not in a layer of this test"
        for module in imports(path):
            other = top_level(module)
            assert LAYER_OF[other] <= LAYER_OF[own], (
                f"{path.relative_to(PACKAGE)} imports {module}, a higher layer")


def test_truth_does_not_import_the_belief():
    # The plant, its sensors and the push never read the controllers' model
    # (they may use the systems' base class, and the terrain's geometry,
    # which truth and belief evaluate each with its own terrain).
    for path in (PACKAGE / "plant").rglob("*.py"):
        for module in imports(path):
            assert top_level(module) in ("conventions", "framework", "leg_chain",
                                         "robot", "plant", "terrain"), (path, module)
