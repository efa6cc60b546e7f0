# a description named uji with melfa's content
mpc compile task.xml --target emb_shipped_name.yaml -o out.json
