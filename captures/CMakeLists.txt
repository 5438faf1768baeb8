# captures/: recording and replaying capture files (SQLite), on top of core. Built with
# the captures issue; nothing is compiled here yet.
