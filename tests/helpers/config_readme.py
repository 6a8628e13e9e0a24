"""config/README.md, generated from the schema's descriptions (so that it cannot drift).

    python tests/helpers/config_readme.py > config/README.md

``tests/unit/test_project.py`` checks that the committed file is what this prints.
"""

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.json"
SAMPLES_SCHEMA = ROOT / "workflow" / "schemas" / "samples.schema.json"


def _resolve(node, defs):
    """``node`` with its ``$ref`` merged in (its own keys and properties win)."""
    while "$ref" in node:
        merged = dict(defs[node["$ref"].split("/")[-1]])
        for key, value in node.items():
            if key == "properties":
                merged["properties"] = merged.get("properties", {}) | value
            elif key != "$ref":
                merged[key] = value
        node = merged
    return node


def _cell(text):
    return " ".join(str(text).split()).replace("|", "\\|")


def _type(node):
    if "enum" in node:
        return " \\| ".join(f"`{v}`" for v in node["enum"])
    kind = node.get("type", "")
    kind = " or ".join(kind) if isinstance(kind, list) else kind
    if kind == "array" and "items" in node:
        kind = f"array of {_type(node['items']) or 'values'}"
    return kind


def _rows(node, defs, prefix):
    node = _resolve(node, defs)
    for key, child in node.get("properties", {}).items():
        child = _resolve(child, defs)
        name = f"{prefix}.{key}" if prefix else key
        default = child.get("default")
        shown = "" if default is None or child.get("properties") else json.dumps(default)
        description = _cell(child.get("description", ""))
        yield f"| `{name}` | {_type(child)} | {shown and f'`{shown}`'} | {description} |"
        if child.get("properties") or "$ref" in child:
            yield from _rows(child, defs, name)
        extra = child.get("additionalProperties")
        if isinstance(extra, dict):
            yield from _rows(extra, defs, f"{name}.<name>")


def render(schema):
    """The config README (markdown) of a schema."""
    defs = schema.get("$defs", {})
    out = ["# Configuration", "",
           "`config/config.yaml` sets every parameter of every figure.  It is validated "
           "against `workflow/schemas/config.schema.json` before any job runs (a wrong "
           "type, an out-of-range value or an unknown key stops the run, naming the "
           "key), and missing keys take the defaults below.  This page is generated "
           "from the schema (`python tests/helpers/config_readme.py > config/README.md`).", "",
           " ".join(schema.get("description", "").split()), ""]
    for section, node in schema["properties"].items():
        node = _resolve(node, defs)
        out += [f"## `{section}`", "", " ".join(node.get("description", "").split()), "",
                "| key | type | default | description |", "|---|---|---|---|"]
        out += list(_rows(node, defs, section))
        if isinstance(node.get("additionalProperties"), dict):
            out += list(_rows(node["additionalProperties"], defs, f"{section}.<name>"))
        out.append("")
    samples = json.loads(SAMPLES_SCHEMA.read_text())
    out += ["## The samples sheet (`config/samples.tsv`)", "",
            " ".join(samples["description"].split()) + "  Each row is validated against "
            "`workflow/schemas/samples.schema.json` (required: "
            + ", ".join(f"`{k}`" for k in samples["required"]) + ").", "",
            "| column | type | default | description |", "|---|---|---|---|"]
    out += [line.replace("| `samples.", "| `", 1) for line in _rows(samples, {}, "samples")]
    out.append("")
    return "\n".join(out)


if __name__ == "__main__":
    print(render(json.loads(SCHEMA.read_text())), end="")
