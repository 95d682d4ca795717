"""Where the OpenImageIO plugin bixel.imageio.so lives, for OIIO_LIBRARY_PATH (OpenImageIO 2.x)
or OPENIMAGEIO_PLUGIN_PATH (3.x)."""

from __future__ import annotations

from pathlib import Path

from ._core import BixelsFileError

PLUGIN_NAME = "bixel.imageio.so"


def plugin_path() -> str:
    """The folder holding bixel.imageio.so; put it on OIIO_LIBRARY_PATH (OpenImageIO 2.x)
    or OPENIMAGEIO_PLUGIN_PATH (3.x). Raises BixelsFileError when this build has no plugin
    (OpenImageIO's development files were not found when it was built)."""
    folder = Path(__file__).resolve().parent / "plugins"
    if not (folder / PLUGIN_NAME).is_file():
        raise BixelsFileError(
            f"the OpenImageIO plugin {PLUGIN_NAME} is not in '{folder}': this bixels build has no plugin "
            "(OpenImageIO's development files were not found when it was built)")
    return str(folder)
