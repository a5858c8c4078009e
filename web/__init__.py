"""The live 3-D lab: Viser scenes and control panel in session processes, the session
manager, and the pages (gallery, live view, presenter view, share links)."""
