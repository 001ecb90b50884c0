# ROSCO open-loop structural control: the TMD stiffness and damping schedule is read from the
# open-loop file and written into the avrSWAP records of StC groups 1..3 (StC_CMODE 5 in the
# StC files). StC_GroupIndex and Ind_StructControl are computed by fowtwin (v5 avrSWAP layout:
# group g starts after record 2800 + 25 (g - 1); K_Z is record +9, C_Z is record +12).
DISCON_in:
  Ext_Interface: 1      # the extended avrSWAP interface that carries the StC records
  OL_Mode: 1            # open-loop control versus time
  OL_BP_Mode: 0         # breakpoints are time [s]
  Ind_Breakpoint: 1     # column 1 of the open-loop file is time
  StC_Mode: 2           # structural control from the open-loop file
