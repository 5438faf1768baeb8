# views/: VTK views of core's CPU snapshots (cascades, cone footprints). Built with the
# workbench issue; nothing is compiled here yet.
