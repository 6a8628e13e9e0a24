"""Figure assembly: the plots (a Dataset in, a Figure out) and the arrangement of
datasets into a figure (Fig. 16's table of one cell's records).  The top layer of the
library: the datasets themselves come from :mod:`oddehd.analysis`.
"""

from .._lazy import lazy_exports

#: Each module and the public names it defines (imported on first use).
_MODULES = {
    "axes": "subplots loglog_above_floor",
    "model": ("plot_waveforms plot_modulus plot_model_figure plot_fig2 plot_fig14 plot_sweep "
              "MAX_SWEEP_PANELS"),
    "verification": "plot_fig3 plot_fig11 plot_fig12",
    "noise": "plot_fig5 plot_fig9 plot_fig10 plot_fig13",
    "from_data": "plot_fig15 plot_fig16",
    "swimming_3d": "plot_fig17 aligned",
    "one_cell": "one_cell_dataset TABLE",
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _MODULES)
