# deploy: toolchains, cross build for the myRIO, libssh sessions, upload and remote run/stop/log (Qt Core).
# Filled by the deploy issue.
