"""The paper's sequences (configs/sequences/*.yaml) and the method variants the table set runs."""

import os

import yaml

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SEQUENCE_DIR = os.path.join(REPO, "configs", "sequences")
DEFAULT_BINARY = os.path.join(REPO, "build", "apps", "the_sean_bench")

DATASET_LABEL = {"rpg": "RPG", "mvsec": "MVSEC", "dsec": "DSEC"}
# Paper order of the sequences (Tables I and II).
PAPER_ORDER = ["rpg_box", "rpg_monitor", "rpg_bin", "rpg_desk",
               "mvsec_indoor_flying1", "mvsec_indoor_flying2", "mvsec_indoor_flying3",
               "dsec_zurich_city_04a", "dsec_zurich_city_04b", "dsec_zurich_city_04c",
               "dsec_zurich_city_04d", "dsec_zurich_city_04e"]

# Variants of one table set: label -> (method preset, --sean scope or None).
# aa-the-sean itself is the "both" row of the ablation (its preset has trigger.sean_scope: both).
VARIANTS = {
    "esvo": ("esvo", None),
    "esvo2": ("esvo2", None),
    "ts-the-sean": ("ts-the-sean", None),
    "aa-the-sean": ("aa-the-sean", None),
    "aa-the-sean-sean-none": ("aa-the-sean", "none"),
    "aa-the-sean-sean-map": ("aa-the-sean", "map"),
    "aa-the-sean-sean-track": ("aa-the-sean", "track"),
    "ts-event-count": ("ts-event-count", None),
    "aa-event-count": ("aa-event-count", None),
}
ABLATION_VARIANT = {"none": "aa-the-sean-sean-none", "map": "aa-the-sean-sean-map",
                    "track": "aa-the-sean-sean-track", "both": "aa-the-sean"}
MAIN_VARIANTS = ["esvo", "esvo2", "ts-the-sean", "aa-the-sean"]


def load_sequences(directory=SEQUENCE_DIR):
    """name -> dict(name, paper_name, dataset, path, gt, twin_preset, window_*) in paper order."""
    seqs = {}
    for f in sorted(os.listdir(directory)):
        if not f.endswith(".yaml"):
            continue
        with open(os.path.join(directory, f)) as fh:
            d = yaml.safe_load(fh)
        d["config_file"] = os.path.join(directory, f)
        seqs[d["name"]] = d
    order = [n for n in PAPER_ORDER if n in seqs] + sorted(n for n in seqs if n not in PAPER_ORDER)
    return {n: seqs[n] for n in order}


def dataset_label(seq):
    return DATASET_LABEL.get(seq.get("dataset", ""), seq.get("dataset", "?").upper())


def resolve_sequences(spec, catalog):
    """Parses --sequences: comma list of names, paper names, dataset names (rpg, mvsec, dsec) or 'all'."""
    if not spec or spec == "all":
        return list(catalog)
    out = []
    for tok in [t.strip() for t in spec.split(",") if t.strip()]:
        hits = [n for n, s in catalog.items()
                if tok in (n, s.get("paper_name"), s.get("dataset"), s.get("twin_preset"))]
        if not hits:
            raise ValueError("unknown sequence '%s' (known: %s, or rpg|mvsec|dsec|all)"
                             % (tok, ", ".join(catalog)))
        out += [h for h in hits if h not in out]
    return out
