"""The desktop editor (PySide6). It shows the document and sends operations to :mod:`medialedit.core`;
it does no geometry of its own."""
