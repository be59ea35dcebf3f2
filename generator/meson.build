# generator: filled in by its issue
