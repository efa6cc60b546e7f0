mpc compile task.xml --target emb_hook.yaml -o out.json
