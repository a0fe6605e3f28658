# The runtime (viewer, headless renderer, physics) arrives with the runtime issue; nothing here yet.
