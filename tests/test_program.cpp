// Program tests of dem (label program): written next.
