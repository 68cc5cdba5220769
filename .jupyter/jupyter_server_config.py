"""JupyterLab for the book's notebooks: ``jupyter lab --config=.jupyter/jupyter_server_config.py`` (README).

A notebook under ``book/`` is saved without its outputs, execution counts and widget state, and with the
notebook metadata the repository keeps, so that running a chapter (and JupyterLab's autosave during a long
run) leaves the clone unmodified; edits to the cells are saved as usual.
"""

VOLATILE_CELL_METADATA = ("execution", "scrolled", "collapsed")


def strip_outputs(model, path, contents_manager, **kwargs):
    if model.get("type") != "notebook" or not path.replace("\\", "/").lstrip("/").startswith("book/"):
        return
    notebook = model["content"]
    metadata = notebook["metadata"]
    metadata.pop("widgets", None)
    if "language_info" in metadata:
        metadata["language_info"] = {"name": metadata["language_info"].get("name", "python")}
    for cell in notebook["cells"]:
        for key in VOLATILE_CELL_METADATA:
            cell["metadata"].pop(key, None)
        if cell["cell_type"] == "code":
            cell["outputs"] = []
            cell["execution_count"] = None


c.ContentsManager.pre_save_hook = strip_outputs  # noqa: F821 (c is the config object Jupyter provides)
