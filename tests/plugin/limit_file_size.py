#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""limit_file_size.py BYTES COMMAND...: runs COMMAND so that no file it writes grows beyond BYTES
(RLIMIT_FSIZE, with SIGXFSZ ignored): a write past the limit fails with EFBIG, "File too large",
as a write to a full disk fails with ENOSPC. Scene tests put it between mpiexec and the launcher,
so that MPI's own start-up is not limited."""
import os
import resource
import signal
import sys

limit = int(sys.argv[1])
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # an ignored signal stays ignored across exec
resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
os.execvp(sys.argv[2], sys.argv[2:])
