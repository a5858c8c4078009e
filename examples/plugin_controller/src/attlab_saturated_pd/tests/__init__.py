"""The package's tests, shipped with it (``python -m pytest --pyargs attlab_saturated_pd``)."""
