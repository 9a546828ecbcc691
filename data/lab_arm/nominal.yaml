# The model a lab starts from: the paper's arm (Table 1 of Arai & Tachi 1991).
model:
  preset: paper_arm
