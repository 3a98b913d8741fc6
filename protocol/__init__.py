"""cdra_protocol: the cdra bus as data, read from its declarations (protocol/README.md).

The declarations (cdra.eds, bus.yaml, errors.yaml, vectors/) are files of this package;
`od_model` reads them, the other modules generate from them (the firmware's object
dictionary and error codes, the DBC, the bus-load budget, the README's object table,
the frame vectors).
"""
