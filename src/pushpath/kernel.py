"""The ``Python (pushpath)`` Jupyter kernel: ipykernel, started under the numerical pins.

``python -m pushpath.kernel -f {connection_file}`` imports :mod:`pushpath` (which applies
:mod:`pushpath.numerics`' pins) before ipykernel starts, so a notebook whose first cell
loads numpy (matplotlib does) still runs the pinned kernels. ``make setup`` points the
kernel spec at it (:func:`pushpath.pipeline.kernel.pin_kernel_spec`).
"""

import pushpath  # noqa: F401  (the pins, before ipykernel loads anything)

if __name__ == "__main__":
    from ipykernel import kernelapp

    kernelapp.launch_new_instance()
