"""cdra_arm: arm files (format: docs/arm-file.md) and the thesis prototype arm.

>>> from cdra_arm import arm_file
>>> arm_file.load().name  # the shipped prototype_arm.yaml
'thesis prototype (Fig. 3.9)'
"""
