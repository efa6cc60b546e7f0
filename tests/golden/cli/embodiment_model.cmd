# model.urdf: /etc/passwd
mpc compile task.xml --target emb_model.yaml -o out.json
