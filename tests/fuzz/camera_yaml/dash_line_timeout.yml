%YAML:1.0
---------------------OOO----------  d-6
---- d
   datpr  datprojeerror: 0.25
