"""Test settings: hypothesis keeps no example database (no files in the
tree); a failing example is printed with its seed to rerun it."""

from hypothesis import settings

settings.register_profile("railmodal", database=None, print_blob=True)
settings.load_profile("railmodal")
