"""The script ``gearframe dashboard`` hands to ``panel serve`` (served at ``/explorer``;
``--args FILE`` arrives in ``sys.argv[1:]``). Run by the server, not imported: the
page itself is built by :func:`gearframe.dashboard.serve.servable_page`."""

import sys

from gearframe.dashboard.serve import servable_page

servable_page(sys.argv[1:])
