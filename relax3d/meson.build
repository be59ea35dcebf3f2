# relax3d: filled in by its issue
